#include "cpu/film/interfacial_flow.h"

#include <algorithm>
#include <limits>

#include "core/flow/point_velocity.h"
#include "core/flow/views_of.h"
#include "core/sim/state_bytes.h"
#include "cpu/film/film_seeding.h"
#include "cpu/film/interface_projection.h"

namespace bubblesim::cpu {

template <int D>
InterfacialFlow<D>::InterfacialFlow(const Scene& scene)
    : spec_(*scene.interfacial_flow), seed_(scene.seed) {}

template <int D>
void InterfacialFlow<D>::initialize(SimState<D>& state) {
  // A resumed run has its film from the checkpoint.
  if (state.film.empty() && state.film.next_id == 0)
    state.film = seedFilm(state.interfaces, state.grid, spec_, seed_);
  else
    updateFilmGeometry(state.film, spec_.spacing * state.grid.dx());
  summarise(state);
}

template <int D>
void InterfacialFlow<D>::run(SimState<D>& state, double dt) {
  FilmParticles<D>& film = state.film;
  const ConstMacView u = constView(state.velocity);
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(film.size());
  std::vector<char> keep(film.size(), 1);
#pragma omp parallel for schedule(dynamic, 1024)
  for (std::ptrdiff_t p = 0; p < n; ++p) {
    Vec<D>& x = film.position[static_cast<std::size_t>(p)];
    Vec<D> moved = rk3Step<D>(u, x, dt);
    if (projectOntoInterface(state.interfaces, state.grid, moved,
                             film.normal[static_cast<std::size_t>(p)]))
      x = moved;
    else
      keep[static_cast<std::size_t>(p)] = 0;
  }
  for (std::size_t p = 0; p < film.size(); ++p)
    if (!keep[p]) {
      lost_volume_ += film.volume[p];
      lost_surfactant_ += film.surfactant[p];
    }
  if (std::find(keep.begin(), keep.end(), 0) != keep.end()) film.keep(keep);
  updateFilmGeometry(film, spec_.spacing * state.grid.dx());
  summarise(state);
}

// Totals over the film; the losses since the start (a frame reports each figure's largest value
// over its substeps: here the latest).
template <int D>
void InterfacialFlow<D>::summarise(const SimState<D>& state) {
  const FilmParticles<D>& film = state.film;
  double volume = 0.0, surfactant = 0.0, area = 0.0, thickest = 0.0;
  for (std::size_t p = 0; p < film.size(); ++p) {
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
