// \brief Grid-to-particle correction (paper §4.2.3): the particles E_i are the primary record of
// ∂Ω_i and the grid is rebuilt from them every substep (particle_to_grid.cpp), so they are not
// moved onto the grid's φ_i = 0; each takes its normal from its own MLS fit; an interface cell
// holding too few particles gets n_seed new ones on the MLS surface of the old particles; of two
// same-facing particles closer than r_RM the one with the larger number density is removed.
// Where the paper is silent or we depart from it (measured on the vortex in a box,
// docs/validation.md):
// - no projection onto φ_i = 0. Sampling φ_i (Catmull-Rom or linear) is biased wherever φ_i's
//   kink at a region's medial axis lies in the stencil — every feature thinner than ~3Δx — and a
//   projection every substep fed that bias back into the particles: the stretched filament of
//   the vortex in a box inflated (+124% area at 64², +33% at 128²). The Losasso fix's
//   disagreement between regions is left to the grid; with the regions' particles advected by
//   the same velocity it stays at the fits' error.
// - sparse cells: |φ_i| < Δx/2 at the centre and fewer than n_seed/2 particles within Δx of it
//   (counting inside the cell flags every cell the interface only clips); new particles are
//   projected onto the MLS fit of the nearest old particle (dropped when there is none within
//   r_MLS: a zero of φ_i without particles is an artefact of the grid, not an interface) and
//   kept only inside the cell they were drawn for. The old particles stay: deleting them, as the
//   paper does, erased one side of every filament thinner than a cell (the seeds all landed on
//   the side of the nearest old particle).
// - spray (not in the paper): before anything else, a particle with fewer than min_neighbours
//   same-facing neighbours within r_MLS is removed. Its fit is degenerate (clamped, degree 0)
//   and claims a shell of cells around it through the closest-particle sign, and reseeding
//   projected new particles onto it: the debris of bubbles broken below the grid's resolution
//   grew touching bubbles by tens of percent (docs/validation.md, extremes).
// - off the surface (not in the paper): after reseeding, a crowded particle farther than
//   max_surface_offset from the surface of its own MLS fit is removed. Nothing pulls a particle
//   back onto the surface it samples, and where the surface flow converges (the rear stagnation
//   point of a rising bubble) it piles particles up and stretches the normal direction: the
//   default scene's rear grew a particle cloud two cells thick by frame 48, whose fits made a
//   one-column spike of φ (docs/rendering.md). Crowded: more particles within Δx than a flat
//   interface holds there at n_seed (2 n_seed in 2D, π n_seed in 3D). A smooth surface's
//   particles sit within 0.05Δx of their fits (the vortex in a box: none beyond 0.1Δx); those of
//   an under-resolved filament or a corner may sit farther but are not crowded, and removing
//   them (a variant without the crowding test) cost a violent swirl 18% of its bubble
//   (tests/stability). Moving every particle onto its fit instead drifts the surface by the
//   fits' bias each substep (a variant: the vortex at 64² +7%).
// - volume correction (not in the paper): after the correction, each non-ambient region's
//   particles move along their normals by δ = (V − V0)/A, at most Δx/4, with V the region's
//   volume by the one-cell Heaviside ramp of φ_i and A = dV/dφ of that measure (the ramp cells
//   times Δx^(d−1)). The record itself returns to the rest volume; Kim et al.'s divergence source
//   (the projection) only slows a drift that the next rebuild from the particles restores.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "cpu/tracking/level_set_sampling.h"
#include "cpu/tracking/mls_surface.h"
#include "cpu/tracking/mlsls_tracker.h"
#include "cpu/tracking/region_parallel.h"

namespace bubblesim::cpu {
namespace {

// Replaces the seeds that the level set placed by their projection onto the MLS surface of the
// nearest old particle, keeping those that land inside their cell.
template <int D>
void projectSeedsOntoMls(const ParticleSet<D>& old, const NeighbourGrid<D>& bins,
                         const Grid<D>& grid, const MlslsSettings& settings, ParticleSet<D>& seeds,
                         const std::vector<Index<D>>& seed_cells) {
  const double dx = grid.dx();
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(seeds.size());
  std::vector<char> keep(seeds.size(), 1);
#pragma omp parallel for schedule(dynamic, 64)
  for (std::ptrdiff_t s = 0; s < n; ++s) {
    const std::size_t k = static_cast<std::size_t>(s);
    const std::int64_t p = bins.closest(seeds.position[k], settings.mls_radius * dx);
    if (p >= 0) {
      const MlsFit<D> fit = fitMls(old, bins, static_cast<std::size_t>(p), settings.mls_radius * dx,
                                   dx, MlsExtent::kPoints);
      const MlsProjection<D> proj = projectOntoMls(fit, seeds.position[k]);
      seeds.position[k] = proj.point;
      seeds.normal[k] = proj.normal;
    } else {
      keep[k] = 0;  // no particle surface here: a zero of φ_i alone is no interface
      continue;
    }
    keep[k] = grid.cellContaining(seeds.position[k]) == seed_cells[k] ? 1 : 0;
  }
  seeds.keep(keep);
}

// The curvature stage reuses a particle's fit only where the fit's normal is within 0.8° of the
// predicted one that framed it (cos ≥ 0.9999): there a fit framed by the corrected normal, as
// the stage would make, differs from it in the second order of that angle. Where advection
// turned the normals further (a violent swirl), the stage fits again.
constexpr double kSharedFitCosine = 0.9999;

// Spray rule (see above): removes the particles with fewer than `min_neighbours` same-facing
// neighbours within r_MLS; returns how many.
template <int D>
std::size_t removeIsolatedParticles(const Grid<D>& grid, const MlslsSettings& settings,
                                    ParticleSet<D>& particles) {
  if (settings.min_neighbours <= 0 || particles.size() == 0) return 0;
  const NeighbourGrid<D> bins(grid, particles.position);
  const double radius = settings.mls_radius * grid.dx();
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(particles.size());
  std::vector<char> keep(particles.size(), 1);
#pragma omp parallel for schedule(dynamic, 256)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const std::size_t p = static_cast<std::size_t>(i);
    int same_facing = 0;
    bins.forEachWithin(particles.position[p], radius, [&](std::uint32_t q, double) {
      if (q != p && particles.normal[q].dot(particles.normal[p]) > 0.0) ++same_facing;
    });
    keep[p] = same_facing >= settings.min_neighbours ? 1 : 0;
  }
  const std::size_t before = particles.size();
  particles.keep(keep);
  return before - particles.size();
}

// Particles within Δx of a particle on a flat interface sampled at n_seed per cell (a segment
// of 2Δx in 2D, a disc of πΔx² in 3D).
inline double flatInterfaceCount(int particles_per_cell, int dimension) {
  return particles_per_cell * (dimension == 2 ? 2.0 : M_PI);
}

// Whether more than `count` particles lie within Δx of x (the off-surface rule's crowding).
template <int D>
bool isCrowded(const NeighbourGrid<D>& bins, const Vec<D>& x, double dx, double count) {
  int near = 0;
  bins.forEachWithin(x, dx, [&](std::uint32_t, double) { ++near; });
  return near > count;
}

// Off-surface rule (see above): removes the particles flagged in `off_surface` (the old ones;
// reseeded ones appended after them stay); returns how many.
template <int D>
std::size_t removeOffSurface(const std::vector<char>& off_surface, ParticleSet<D>& particles,
                             std::vector<double>* curvature) {
  const auto gone = static_cast<std::size_t>(
      std::count(off_surface.begin(), off_surface.end(), static_cast<char>(1)));
  if (gone == 0) return 0;
  std::vector<char> keep(particles.size(), 1);
  for (std::size_t p = 0; p < off_surface.size(); ++p) keep[p] = off_surface[p] ? 0 : 1;
  particles.keep(keep);
  if (curvature) keepFlagged(*curvature, keep);
  return gone;
}

// Volume correction (see above): moves region `id`'s particles along their normals towards the
// rest volume; returns the shift δ in cells (positive: inwards).
template <int D>
double correctRegionVolume(const RegionalLevelSet<D>& phi, const Grid<D>& grid, double rest_volume,
                           ParticleSet<D>& particles) {
  if (particles.size() == 0) return 0.0;
  const double shift = restVolumeShift(phi, grid, rest_volume);
  for (std::size_t p = 0; p < particles.size(); ++p)
    particles.position[p] -= shift * particles.normal[p];
  return shift / grid.dx();
}

}  // namespace

template <int D>
CorrectionCounts correctParticles(const RegionalLevelSet<D>& phi, const Grid<D>& grid,
                                  const MlslsSettings& settings, int region, std::uint64_t draw,
                                  ParticleSet<D>& particles, std::vector<double>* curvature,
                                  const std::vector<OwnFit<D>>* known) {
  CorrectionCounts counts;
  const double dx = grid.dx();
  counts.spray_removed = removeIsolatedParticles(grid, settings, particles);
  // The spray rule renumbers the particles: then every fit is made here.
  if (known && (counts.spray_removed > 0 || known->size() != particles.size())) known = nullptr;
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(particles.size());
  // Positions stay where advection put them; normals come from each particle's own MLS fit
  // (the predicted normal of the advection only builds the fit's frame), and so, when asked,
  // does the curvature stage's circle-consistent curvature (one fit, docs/method.md §5). The
  // bins serve the reseeding too: the positions do not change before it.
  const NeighbourGrid<D> old_bins(grid, particles.position);
  std::vector<char> off_surface;  // per old particle; removed after the reseeding needs them
  {
    std::vector<Vec<D>> normals(particles.size());
    if (curvature) curvature->assign(particles.size(), 0.0);
    off_surface.assign(particles.size(), 0);
    const double max_offset = settings.max_surface_offset * dx;
    const double crowded = flatInterfaceCount(settings.particles_per_cell, D);
#pragma omp parallel for schedule(dynamic, 256)
    for (std::ptrdiff_t p = 0; p < n; ++p) {
      const std::size_t q = static_cast<std::size_t>(p);
      OwnFit<D> own;
      if (known && (*known)[q].valid) {
        own = (*known)[q];
      } else {
        const MlsFit<D> fit =
            fitMls(particles, old_bins, q, settings.mls_radius * dx, dx, MlsExtent::kPoints);
        const MlsProjection<D> at = projectOntoMls(fit, particles.position[q]);
        own = {
            at.normal, at.distance,
            curvature
                ? projectOntoMls(fit, particles.position[q], MlsModel::kCircleConsistent).curvature
                : 0.0,
            true};
      }
      normals[q] = own.normal;
      off_surface[q] = max_offset > 0.0 && std::abs(own.distance) > max_offset &&
                               isCrowded(old_bins, particles.position[q], dx, crowded)
                           ? 1
                           : 0;
      if (curvature)
        (*curvature)[q] = normals[q].dot(particles.normal[q].normalized()) >= kSharedFitCosine
                              ? own.curvature
                              : std::numeric_limits<double>::quiet_NaN();
    }
    particles.normal = std::move(normals);
  }
  std::vector<char> keep;

  // Reseeding: cells the interface crosses near their centre (|φ_i| < Δx/2) with fewer than
  // n_seed/2 particles within Δx of the centre. (Counting inside the cell, as the paper does,
  // flags every cell the interface only clips — most of them — and redraws their particles
  // every substep; the disc of radius Δx holds ≥ 1.7 cells' worth of interface.)
  std::vector<Index<D>> sparse;
  std::vector<Index<D>> candidates;
  phi.forEachCell([&](const Index<D>& c) {
    if (std::abs(phi.value(c)) < 0.5 * dx) candidates.push_back(c);
  });
  std::vector<char> is_sparse(candidates.size(), 0);
#pragma omp parallel for schedule(dynamic, 256)
  for (std::ptrdiff_t k = 0; k < static_cast<std::ptrdiff_t>(candidates.size()); ++k) {
    int near = 0;
    old_bins.forEachWithin(grid.cellCenter(candidates[static_cast<std::size_t>(k)]), dx,
                           [&](std::uint32_t, double) { ++near; });
    is_sparse[static_cast<std::size_t>(k)] = 2 * near < settings.particles_per_cell ? 1 : 0;
  }
  for (std::size_t k = 0; k < candidates.size(); ++k)
    if (is_sparse[k]) sparse.push_back(candidates[k]);
  if (!sparse.empty()) {
    ParticleSet<D> seeds;
    std::vector<Index<D>> seed_cells;
    appendSeeds(phi, grid, settings, region, draw, sparse, seeds);
    for (const Vec<D>& x : seeds.position) seed_cells.push_back(grid.cellContaining(x));
    // appendSeeds keeps only seeds inside the cell they were drawn for; so must the MLS step.
    projectSeedsOntoMls(particles, old_bins, grid, settings, seeds, seed_cells);
    std::vector<char> reseeded(phi.storedCells(), 0);
    for (const Index<D>& c : sparse) reseeded[phi.storedIndex(c)] = 1;
    for (std::size_t k = 0; k < seeds.size(); ++k) {
      const Index<D> c = grid.cellContaining(seeds.position[k]);
      if (!phi.inBox(c) || !reseeded[phi.storedIndex(c)]) continue;
      particles.add(seeds.position[k], seeds.normal[k]);
      if (curvature) curvature->push_back(std::numeric_limits<double>::quiet_NaN());
    }
    counts.reseeded_cells = sparse.size();
  }

  counts.off_surface_removed = removeOffSurface(off_surface, particles, curvature);

  // Removal, greedily from the sparsest: a kept particle deletes its neighbours within r_RM,
  // so of two close particles the one with the larger number density goes, and the survivors
  // are at least r_RM apart (a maximal independent set; serial, in a fixed order).
  const NeighbourGrid<D> bins(grid, particles.position);
  const std::ptrdiff_t m = static_cast<std::ptrdiff_t>(particles.size());
  std::vector<std::uint32_t> density(particles.size(), 0);
#pragma omp parallel for schedule(dynamic, 1024)
  for (std::ptrdiff_t p = 0; p < m; ++p) {
    std::uint32_t c = 0;
    bins.forEachWithin(particles.position[static_cast<std::size_t>(p)], dx,
                       [&](std::uint32_t, double) { ++c; });
    density[static_cast<std::size_t>(p)] = c;
  }
  std::vector<std::uint32_t> order(particles.size());
  for (std::size_t p = 0; p < order.size(); ++p) order[p] = static_cast<std::uint32_t>(p);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return density[a] < density[b]; });
  keep.assign(particles.size(), 1);
  const double r_rm = settings.removal_radius * dx;
  for (std::uint32_t p : order) {
    if (!keep[p]) continue;
    bins.forEachWithin(particles.position[p], r_rm, [&](std::uint32_t q, double) {
      // The other side of a filament thinner than r_RM is another surface: keep it.
      if (q != p && particles.normal[q].dot(particles.normal[p]) > 0) keep[q] = 0;
    });
  }
  const std::size_t crowded = particles.size();
  particles.keep(keep);
  if (curvature) keepFlagged(*curvature, keep);
  counts.removed = crowded - particles.size();
  return counts;
}

template <int D>
void GridToParticle<D>::run(SimState<D>& state, double) {
  InterfaceState<D>& in = state.interfaces;
  CorrectionCounts total;
  state.particle_curvature.resize(fit_curvatures_ ? in.phi.size() : 0);
  std::vector<CorrectionCounts> counts(in.phi.size());
  forEachRegion(
      in.phi.size(), [&](std::size_t id) { return state.particles[id].size(); },
      [&](std::size_t id) {
        const bool fitted =
            state.particle_own_fit_substep == state.substep && id < state.particle_own_fit.size();
        counts[id] =
            correctParticles(in.phi[id], state.grid, this->settings_, static_cast<int>(id),
                             static_cast<std::uint64_t>(state.substep) + 1, state.particles[id],
                             fit_curvatures_ ? &state.particle_curvature[id] : nullptr,
                             fitted ? &state.particle_own_fit[id] : nullptr);
      });
  for (const CorrectionCounts& c : counts) {
    total.reseeded_cells += c.reseeded_cells;
    total.removed += c.removed;
    total.spray_removed += c.spray_removed;
    total.off_surface_removed += c.off_surface_removed;
  }
  state.particle_curvature_substep = fit_curvatures_ ? state.substep : -1;
  state.particle_own_fit_substep = -1;  // consumed: the particles change from here on
  double largest_shift = 0.0;
  if (this->settings_.volume_correction)
    for (std::size_t id = 1; id < in.phi.size(); ++id) {
      const double shift = correctRegionVolume(
          in.phi[id], state.grid, in.table[static_cast<int>(id)].rest_volume, state.particles[id]);
      largest_shift = std::max(largest_shift, std::abs(shift));
    }
  this->diagnostics_ = {{"reseeded_cells", static_cast<double>(total.reseeded_cells)},
                        {"removed", static_cast<double>(total.removed)},
                        {"spray_removed", static_cast<double>(total.spray_removed)},
                        {"off_surface_removed", static_cast<double>(total.off_surface_removed)},
                        {"volume_shift_cells", largest_shift}};
}

template CorrectionCounts correctParticles<2>(const RegionalLevelSet<2>&, const Grid<2>&,
                                              const MlslsSettings&, int, std::uint64_t,
                                              ParticleSet<2>&, std::vector<double>*,
                                              const std::vector<OwnFit<2>>*);
template CorrectionCounts correctParticles<3>(const RegionalLevelSet<3>&, const Grid<3>&,
                                              const MlslsSettings&, int, std::uint64_t,
                                              ParticleSet<3>&, std::vector<double>*,
                                              const std::vector<OwnFit<3>>*);
template class GridToParticle<2>;
template class GridToParticle<3>;

}  // namespace bubblesim::cpu
