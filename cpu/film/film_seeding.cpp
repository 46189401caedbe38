#include "cpu/film/film_seeding.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/sim/seeded_draw.h"
#include "cpu/film/film_flow.h"
#include "cpu/film/interface_projection.h"
#include "cpu/film/surface_kernel.h"
#include "cpu/film/surface_sph.h"

namespace bubblesim::cpu {

// Relaxation steps and their size (docs/validation.md "Film particles": on the seeded sphere the
// spread of the areas falls from 20% to 6.4% in 40 steps of 0.4).
constexpr int kEvenOutSteps = 40;
constexpr double kEvenOutStep = 0.4;

// Evens out the seeded particles, the purpose of the paper's redistribution (appendix C eq. 4),
// towards the balance of a uniform surface pressure (pressureForces with q = A²), which is also
// where a film of uniform Γ starts at rest: steps x ← x + c s² F_i/A_i, each followed by the
// projection back onto the interface. A particle the projection cannot place stays where it
// was.
template <int D>
void evenOut(FilmParticles<D>& film, const InterfaceState<D>& interfaces, const Grid<D>& grid,
             double s) {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(film.size());
  for (int step = 0; step < kEvenOutSteps && n > 0; ++step) {
    const SurfaceSph<D> sph = filmOperators(film, s);
    std::vector<double> q(film.size());  // A_i²: a uniform surface pressure
    for (std::size_t i = 0; i < film.size(); ++i) q[i] = sph.area()[i] * sph.area()[i];
    const std::vector<Vec<D>> forces = pressureForces(sph, q);
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t p = 0; p < n; ++p) {
      const auto i = static_cast<std::size_t>(p);
      Vec<D> x = film.position[i] + kEvenOutStep * s * s * forces[i] / sph.area()[i];
      Vec<D> normal = film.normal[i];
      if (projectOntoInterface(interfaces, grid, x, normal)) {
        film.position[i] = x;
        film.normal[i] = normal;
      }
    }
  }
}

template <int D>
FilmParticles<D> seedFilm(const InterfaceState<D>& interfaces, const Grid<D>& grid,
                          const InterfacialFlowSpec& spec, std::uint64_t seed) {
  const double s = spec.spacing * grid.dx();
  Index<D> points;
  std::size_t total = 1;
  for (int a = 0; a < D; ++a) {
    points[a] = static_cast<int>(std::ceil(grid.size()[a] / s));
    total *= static_cast<std::size_t>(points[a]);
  }
  // Slab by slab along the last axis (the lattice can hold many more points than the film),
  // each slab's points in parallel, appended in lattice order.
  const std::size_t slab = total / static_cast<std::size_t>(points[D - 1]);
  std::vector<Vec<D>> where(slab), normal(slab);
  std::vector<char> kept(slab);
  FilmParticles<D> film;
  for (std::size_t first = 0; first < total; first += slab) {
    std::fill(kept.begin(), kept.end(), 0);
#pragma omp parallel for schedule(dynamic, 1024)
    for (std::ptrdiff_t k = 0; k < static_cast<std::ptrdiff_t>(slab); ++k) {
      std::size_t rest = first + static_cast<std::size_t>(k);
      std::uint64_t draw = splitMix64(seed ^ 0xF11Aull) ^ static_cast<std::uint64_t>(rest);
      Vec<D> x;
      for (int a = 0; a < D; ++a) {
        const auto i = static_cast<double>(rest % static_cast<std::size_t>(points[a]));
        rest /= static_cast<std::size_t>(points[a]);
        x[a] = grid.origin()[a] + (i + unitDraw(draw)) * s;
      }
      // Only cells near an interface (φ_G within a cell and a half of it) can hold one.
      if (interfaces.phi_global(grid.cellContaining(x)) < -1.5 * grid.dx()) continue;
      const ClosestInterface<D> near = closestInterface(interfaces, grid, x);
      // Within s/2 of it, ψ/|∇ψ| the distance (ψ is one only where φ_a = −φ_b exactly).
      if (!near.found || !(std::abs(near.psi) < 0.5 * s * near.gradient.norm())) continue;
      Vec<D> m;
      if (!projectOntoInterface(interfaces, grid, x, m)) continue;
      where[static_cast<std::size_t>(k)] = x;
      normal[static_cast<std::size_t>(k)] = m;
      kept[static_cast<std::size_t>(k)] = 1;
    }
    for (std::size_t k = 0; k < slab; ++k) {
      if (!kept[k]) continue;
      film.position.push_back(where[k]);
      film.normal.push_back(normal[k]);
      film.velocity.push_back(Vec<D>::Zero());
      film.id.push_back(film.next_id++);
    }
  }
  evenOut(film, interfaces, grid, s);
  // After evening out, each particle's area stands for its share of the film: the film starts at
  // η₀ and Γ₀ everywhere.
  film.volume.assign(film.size(), 0.0);
  film.surfactant.assign(film.size(), 0.0);
  updateFilmGeometry(film, s);
  for (std::size_t p = 0; p < film.size(); ++p) {
    film.volume[p] = spec.thickness * film.area[p];
    film.surfactant[p] = spec.surfactant * film.area[p];
  }
  updateFilmGeometry(film, s);
  return film;
}

template <int D>
SurfaceSph<D> filmOperators(const FilmParticles<D>& film, double spacing) {
  return SurfaceSph<D>(film.position, film.normal, kFilmSupportSpacings * spacing,
                       SurfaceOperator::kSph);
}

template <int D>
void updateFilmGeometry(FilmParticles<D>& film, const SurfaceSph<D>& operators) {
  film.area = operators.area();
  film.thickness.resize(film.size());
  film.concentration.resize(film.size());
  for (std::size_t p = 0; p < film.size(); ++p) {
    film.thickness[p] = film.volume[p] / film.area[p];
    film.concentration[p] = film.surfactant[p] / film.area[p];
  }
}

template <int D>
void updateFilmGeometry(FilmParticles<D>& film, double spacing) {
  film.area.clear();
  film.thickness.clear();
  film.concentration.clear();
  if (film.empty()) return;
  updateFilmGeometry(film, filmOperators(film, spacing));
}

template FilmParticles<2> seedFilm<2>(const InterfaceState<2>&, const Grid<2>&,
                                      const InterfacialFlowSpec&, std::uint64_t);
template FilmParticles<3> seedFilm<3>(const InterfaceState<3>&, const Grid<3>&,
                                      const InterfacialFlowSpec&, std::uint64_t);
template SurfaceSph<2> filmOperators<2>(const FilmParticles<2>&, double);
template SurfaceSph<3> filmOperators<3>(const FilmParticles<3>&, double);
template void updateFilmGeometry<2>(FilmParticles<2>&, const SurfaceSph<2>&);
template void updateFilmGeometry<3>(FilmParticles<3>&, const SurfaceSph<3>&);
template void updateFilmGeometry<2>(FilmParticles<2>&, double);
template void updateFilmGeometry<3>(FilmParticles<3>&, double);

}  // namespace bubblesim::cpu
