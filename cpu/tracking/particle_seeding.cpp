// \brief Sampling an interface with MLSLS particles (paper §4.2.3 "reseed"): n_seed random points
// per interface cell (|φ_i| < Δx) moved onto φ_i = 0, kept when they stay in their cell. Draws are
// a hash of (scene seed, region, cell, draw number), so a run reproduces exactly for any thread
// count and after a restart.
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <vector>

#include "core/sim/seeded_draw.h"
#include "cpu/tracking/level_set_sampling.h"
#include "cpu/tracking/mlsls_tracker.h"

namespace bubblesim::cpu {
template <int D>
bool projectOntoLevelSet(const RegionalLevelSet<D>& phi, const Grid<D>& grid, Vec<D>& x,
                         Vec<D>& normal) {
  const double dx = grid.dx();
  Vec<D> gradient;
  for (int iteration = 0; iteration < 10; ++iteration) {
    const double v = sampleLevelSet(phi, grid, x, gradient);
    const double g2 = gradient.squaredNorm();
    if (!(g2 > 1e-6) || std::abs(v) >= 0.9 * phi.band()) return false;
    Vec<D> step = v * gradient / g2;
    const double length = step.norm();
    if (length > dx) step *= dx / length;
    x -= step;
    if (length < 1e-7 * dx) break;
  }
  const double v = sampleLevelSet(phi, grid, x, gradient);
  if (!(std::abs(v) < 1e-4 * dx) || !(gradient.squaredNorm() > 1e-6)) return false;
  normal = gradient.normalized();
  return true;
}

template <int D>
std::size_t snapToExactSurface(
    const std::function<double(std::size_t particle, const Vec<D>& x)>& distance, double dx,
    ParticleSet<D>& particles) {
  const double h = 1e-3 * dx;  // central differences: exact for a linear distance
  std::size_t moved = 0;
#pragma omp parallel for schedule(dynamic, 256) reduction(+ : moved)
  for (std::ptrdiff_t p = 0; p < static_cast<std::ptrdiff_t>(particles.size()); ++p) {
    const std::size_t q = static_cast<std::size_t>(p);
    auto gradientAt = [&](const Vec<D>& x) {
      Vec<D> g;
      for (int a = 0; a < D; ++a) {
        Vec<D> e = Vec<D>::Zero();
        e[a] = h;
        g[a] = (distance(q, x + e) - distance(q, x - e)) / (2 * h);
      }
      return g;
    };
    Vec<D> x = particles.position[q];
    bool converged = false;
    for (int iteration = 0; iteration < 8 && !converged; ++iteration) {
      const Vec<D> g = gradientAt(x);
      const double g2 = g.squaredNorm();
      if (!(g2 > 0.25)) break;  // a crease or a degenerate point: |∇d| = 1 elsewhere
      const double d = distance(q, x);
      x -= d * g / g2;
      // Relative to the coordinates too: far from the origin 1e-12·Δx is below their rounding.
      converged = std::abs(d) <
                  1e-12 * dx + 8 * std::numeric_limits<double>::epsilon() * x.cwiseAbs().maxCoeff();
    }
    if (!converged || (x - particles.position[q]).norm() > 0.25 * dx) continue;
    const Vec<D> normal = gradientAt(x).normalized();
    if (!(normal.dot(particles.normal[q].normalized()) > 0.5)) continue;
    particles.position[q] = x;
    particles.normal[q] = normal;
    ++moved;
  }
  return moved;
}

template <int D>
void appendSeeds(const RegionalLevelSet<D>& phi, const Grid<D>& grid, const MlslsSettings& settings,
                 int region, std::uint64_t draw, const std::vector<Index<D>>& cells,
                 ParticleSet<D>& out) {
  const double dx = grid.dx();
  const std::ptrdiff_t count = static_cast<std::ptrdiff_t>(cells.size());
  std::vector<ParticleSet<D>> per_cell(cells.size());
#pragma omp parallel for schedule(dynamic, 64)
  for (std::ptrdiff_t s = 0; s < count; ++s) {
    const Index<D>& c = cells[static_cast<std::size_t>(s)];
    std::uint64_t state =
        splitMix64(settings.seed ^ splitMix64(static_cast<std::uint64_t>(region) ^
                                              splitMix64(grid.cellLinear(c) ^ splitMix64(draw))));
    const Vec<D> corner = grid.cellCenter(c) - Vec<D>::Constant(0.5 * dx);
    for (int k = 0; k < settings.particles_per_cell; ++k) {
      Vec<D> x;
      for (int a = 0; a < D; ++a) x[a] = corner[a] + unitDraw(state) * dx;
      Vec<D> n;
      // Only points that land in the cell they were drawn for: Newton on an under-resolved φ
      // may find a zero crossing cells away.
      if (projectOntoLevelSet(phi, grid, x, n) && grid.cellContaining(x) == c)
        per_cell[static_cast<std::size_t>(s)].add(x, n);
    }
  }
  for (const ParticleSet<D>& cell : per_cell)
    for (std::size_t k = 0; k < cell.size(); ++k) out.add(cell.position[k], cell.normal[k]);
}

template <int D>
ParticleSet<D> seedParticles(const RegionalLevelSet<D>& phi, const Grid<D>& grid,
                             const MlslsSettings& settings, int region, std::uint64_t draw) {
  std::vector<Index<D>> cells;
  phi.forEachCell([&](const Index<D>& c) {
    if (std::abs(phi.value(c)) < grid.dx()) cells.push_back(c);
  });
  ParticleSet<D> set;
  appendSeeds(phi, grid, settings, region, draw, cells, set);
  return set;
}

template bool projectOntoLevelSet<2>(const RegionalLevelSet<2>&, const Grid<2>&, Vec<2>&, Vec<2>&);
template bool projectOntoLevelSet<3>(const RegionalLevelSet<3>&, const Grid<3>&, Vec<3>&, Vec<3>&);
template std::size_t snapToExactSurface<2>(const std::function<double(std::size_t, const Vec<2>&)>&,
                                           double, ParticleSet<2>&);
template std::size_t snapToExactSurface<3>(const std::function<double(std::size_t, const Vec<3>&)>&,
                                           double, ParticleSet<3>&);
template void appendSeeds<2>(const RegionalLevelSet<2>&, const Grid<2>&, const MlslsSettings&, int,
                             std::uint64_t, const std::vector<Index<2>>&, ParticleSet<2>&);
template void appendSeeds<3>(const RegionalLevelSet<3>&, const Grid<3>&, const MlslsSettings&, int,
                             std::uint64_t, const std::vector<Index<3>>&, ParticleSet<3>&);
template ParticleSet<2> seedParticles<2>(const RegionalLevelSet<2>&, const Grid<2>&,
                                         const MlslsSettings&, int, std::uint64_t);
template ParticleSet<3> seedParticles<3>(const RegionalLevelSet<3>&, const Grid<3>&,
                                         const MlslsSettings&, int, std::uint64_t);

}  // namespace bubblesim::cpu
