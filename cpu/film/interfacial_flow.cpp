#include "cpu/film/interfacial_flow.h"

#include <algorithm>
#include <limits>
#include <memory>

#include "core/flow/point_velocity.h"
#include "core/flow/views_of.h"
#include "core/sim/state_bytes.h"
#include "cpu/film/film_flow.h"
#include "cpu/film/film_seeding.h"
#include "cpu/film/interface_projection.h"

namespace bubblesim::cpu {

// u turned into the plane normal to n, its speed kept (a particle carried along a curved film
// keeps its speed; cutting off the normal part instead would slow it by O(|u|Δt/R)² a substep).
template <int D>
Vec<D> turnedIntoPlane(const Vec<D>& u, const Vec<D>& n) {
  const Vec<D> tangent = u - n.dot(u) * n;
  const double length = tangent.norm();
  return length > 0.0 ? (u.norm() / length) * tangent : tangent;
}

template <int D>
InterfacialFlow<D>::InterfacialFlow(const Scene& scene)
    : spec_(*scene.interfacial_flow), seed_(scene.seed) {
  constants_.rt = spec_.rt();
  constants_.density = spec_.density;
  for (int a = 0; a < D; ++a) constants_.gravity[a] = scene.gravity[static_cast<std::size_t>(a)];
}

template <int D>
void InterfacialFlow<D>::initialize(SimState<D>& state) {
  // A resumed run has its film from the checkpoint.
  if (state.film.empty() && state.film.next_id == 0)
    state.film = seedFilm(state.interfaces, state.grid, spec_, seed_);
  summarise(state);
}

template <int D>
TimeStepLimit InterfacialFlow<D>::limit(const SimState<D>& state) const {
  return filmTimeStepLimit(state.film, spacing(state), constants_);
}

// Appendix C.1-2 as kick-drift-kick (leapfrog; a kick first and a drift after would start every
// particle from rest a substep late): half the acceleration on the film as it is, then each
// particle moves with the normal part of u_G (its SSP-RK3 displacement along n) and its own u⊤,
// is projected back onto the interface between its two closest regions with u⊤ turned into the
// new tangent plane, the geometry is updated, and the other half of the acceleration follows.
template <int D>
void InterfacialFlow<D>::run(SimState<D>& state, double dt) {
  FilmParticles<D>& film = state.film;
  if (film.empty()) return;
  // Rebuilt where the film came from a seeding or a checkpoint: the same particles make the same
  // operators.
  if (!operators_ || operators_->size() != film.size())
    operators_ = std::make_unique<SurfaceSph<D>>(filmOperators(film, spacing(state)));
  accelerateFilm(film, *operators_, constants_, 0.5 * dt);
  const ConstMacView u = constView(state.velocity);
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(film.size());
  std::vector<char> keep(film.size(), 1);
#pragma omp parallel for schedule(dynamic, 1024)
  for (std::ptrdiff_t p = 0; p < n; ++p) {
    const auto i = static_cast<std::size_t>(p);
    Vec<D>& x = film.position[i];
    Vec<D>& normal = film.normal[i];
    const Vec<D> along_flow = rk3Step<D>(u, x, dt) - x;
    Vec<D> moved = x + normal.dot(along_flow) * normal + dt * film.velocity[i];
    if (!projectOntoInterface(state.interfaces, state.grid, moved, normal)) {
      keep[i] = 0;
      continue;
    }
    x = moved;
    film.velocity[i] = turnedIntoPlane(film.velocity[i], normal);
  }
  for (std::size_t p = 0; p < film.size(); ++p)
    if (!keep[p]) {
      lost_volume_ += film.volume[p];
      lost_surfactant_ += film.surfactant[p];
    }
  if (std::find(keep.begin(), keep.end(), 0) != keep.end()) film.keep(keep);
  operators_ = std::make_unique<SurfaceSph<D>>(filmOperators(film, spacing(state)));
  updateFilmGeometry(film, *operators_);
  accelerateFilm(film, *operators_, constants_, 0.5 * dt);
  summarise(state);
}

// Totals over the film; the losses since the start (a frame reports each figure's largest value
// over its substeps: here the latest).
template <int D>
void InterfacialFlow<D>::summarise(const SimState<D>& state) {
  const FilmParticles<D>& film = state.film;
  double volume = 0.0, surfactant = 0.0, area = 0.0, thickest = 0.0, fastest = 0.0;
  for (std::size_t p = 0; p < film.size(); ++p) {
    fastest = std::max(fastest, film.velocity[p].norm());
    volume += film.volume[p];
    area += film.area[p];
    surfactant += film.surfactant[p];
    thickest = std::max(thickest, film.thickness[p]);
  }
  diagnostics_ = {{"particles", static_cast<double>(film.size())},
                  {"volume", volume},
                  {"surfactant", surfactant},
                  {"area", area},
                  {"thickest", thickest},
                  {"fastest", fastest},
                  {"lost_volume", lost_volume_},
                  {"lost_surfactant", lost_surfactant_}};
}

// The film itself is part of SimState (core/sim/simulation.cpp saves it); the stage keeps only
// its losses.
template <int D>
void InterfacialFlow<D>::saveState(std::vector<char>& out) const {
  state_bytes::put(out, lost_volume_);
  state_bytes::put(out, lost_surfactant_);
}

template <int D>
void InterfacialFlow<D>::loadState(const SimState<D>&, const char*& p, const char* end) {
  lost_volume_ = state_bytes::get<double>(p, end);
  lost_surfactant_ = state_bytes::get<double>(p, end);
}

template class InterfacialFlow<2>;
template class InterfacialFlow<3>;

}  // namespace bubblesim::cpu
