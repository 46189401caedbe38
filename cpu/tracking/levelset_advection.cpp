// \brief Advection of the regional level sets (standard level-set tracker): semi-Lagrangian or
// MacCormack, by the per-point arithmetic of core/flow/advection_kernels.h that velocity
// advection uses too.
#include <algorithm>
#include <cmath>

#include "core/flow/advection_kernels.h"
#include "core/flow/mac_interpolation.h"
#include "core/flow/views_of.h"
#include "cpu/sources/nozzle.h"
#include "cpu/tracking/levelset_tracker.h"
#include "cpu/tracking/region_parallel.h"

namespace bubblesim::cpu {
namespace {

// The box a region needs after moving up to `margin` cells: its band, grown, clamped.
template <int D>
void followingBox(const RegionalLevelSet<D>& phi, const Grid<D>& grid, int margin, Index<D>& lo,
                  Index<D>& hi) {
  lo = grid.resolution();
  hi = Index<D>::Zero();
  for (std::size_t n = 0; n < phi.storedCells(); ++n) {
    if (phi.data()[n] >= phi.band()) continue;
    const Index<D> c = phi.cellAt(n);
    lo = lo.cwiseMin(c);
    hi = hi.cwiseMax(c + Index<D>::Ones());
  }
  if ((lo.array() >= hi.array()).any()) {  // nothing left in the band: keep the box
    lo = phi.lo();
    hi = phi.hi();
    return;
  }
  lo = (lo.array() - margin).matrix().cwiseMax(Index<D>::Zero());
  hi = (hi.array() + margin).matrix().cwiseMin(grid.resolution());
}

}  // namespace

// The cell-centre lattice of a box in global grid coordinates (cell centres at i + 0.5), so the
// shared interpolation (core/flow/mac_interpolation.h) samples it clamped to the box's edges.
template <int D>
Lattice boxLattice(const Grid<D>& grid, const RegionalLevelSet<D>& phi) {
  Lattice lattice = cellLattice(gridShape(grid), phi.data());
  for (int a = 0; a < D; ++a) {
    lattice.size[a] = phi.hi()[a] - phi.lo()[a];
    lattice.first[a] = phi.lo()[a] + 0.5;
  }
  return lattice;
}

template <int D>
void LevelSetAdvection<D>::run(SimState<D>& state, double dt) {
  const Grid<D>& grid = state.grid;
  const ConstMacView vel = constView(state.velocity);
  const double cfl = dt / grid.dx();
  const double travel = state.velocity.maxAbsComponent() * std::sqrt(double(D)) * cfl;
  const int margin = static_cast<int>(std::ceil(travel)) + 2;
  InterfaceState<D>& interfaces = state.interfaces;
  forEachRegion(
      interfaces.phi.size(), [&](std::size_t id) { return interfaces.phi[id].storedCells(); },
      [&](std::size_t id) {
        const RegionalLevelSet<D>& old = interfaces.phi[id];
        Index<D> lo = old.lo(), hi = old.hi();
        if (id != 0) followingBox(old, grid, margin, lo, hi);  // the ambient spans the domain
        // The box keeps at least two cells of +band beyond the band, so sampling clamped to its
        // edge reads "far outside" there (and extrapolates only at the domain's walls).
        const Lattice before = boxLattice(grid, old);
        RegionalLevelSet<D> forward(grid, lo, hi, interfaces.band);
        const std::ptrdiff_t count = static_cast<std::ptrdiff_t>(forward.storedCells());
        auto coordinate = [&](std::size_t n, double g[3]) {
          const Index<D> c = forward.cellAt(n);
          g[0] = g[1] = g[2] = 0.5;
          for (int a = 0; a < D; ++a) g[a] = c[a] + 0.5;
        };
#pragma omp parallel for schedule(static)
        for (std::ptrdiff_t n = 0; n < count; ++n) {
          double g[3];
          coordinate(static_cast<std::size_t>(n), g);
          forward.setStored(static_cast<std::size_t>(n), semiLagrangianValue(vel, before, g, cfl));
        }
        if (scheme_ == AdvectionScheme::kMacCormack) {
          // Selle et al. 2008: φ^ + (φ − φ~)/2, clamped to the values the forward step blended.
          RegionalLevelSet<D> corrected(grid, lo, hi, interfaces.band);
          const Lattice ahead = boxLattice(grid, forward);
#pragma omp parallel for schedule(static)
          for (std::ptrdiff_t n = 0; n < count; ++n) {
            double g[3];
            coordinate(static_cast<std::size_t>(n), g);
            const double here = old.value(forward.cellAt(static_cast<std::size_t>(n)));
            corrected.setStored(
                static_cast<std::size_t>(n),
                macCormackCorrected(vel, before, ahead, here, forward.data()[n], g, cfl));
          }
          interfaces.phi[id] = std::move(corrected);
        } else {
          interfaces.phi[id] = std::move(forward);
        }
        letTheAmbientIn(state, id, margin, cfl);
      });
}

template <int D>
void LevelSetAdvection<D>::letTheAmbientIn(SimState<D>& state, std::size_t id, int margin,
                                           double cfl) const {
  RegionalLevelSet<D>& phi = state.interfaces.phi[id];
  const Grid<D>& grid = state.grid;
  const ConstMacView vel = constView(state.velocity);
  const float outside = id == 0 ? -phi.band() : phi.band();
  std::vector<Nozzle<D>> pouring;  // their cells keep the liquid that the source pours in
  for (const SourceSpec& source : sources_)
    if (pours(source, state.time)) pouring.push_back(nozzleOf<D>(source, grid));
  for (int a = 0; a < D; ++a)
    for (int side = 0; side < 2; ++side) {
      const int wall = side == 0 ? 0 : grid.resolution()[a];
      if (!open_[a][side] || (side == 0 ? phi.lo()[a] != 0 : phi.hi()[a] != wall)) continue;
      // The layers of the box next to the open side that a backtrace can leave the domain from.
      Index<D> lo = phi.lo(), hi = phi.hi() - Index<D>::Ones();
      if (side == 0)
        hi[a] = std::min(hi[a], margin);
      else
        lo[a] = std::max(lo[a], wall - 1 - margin);
      // Past the last cell centre the sampling clamped: the value there is blended towards the
      // ghost beyond the side, which holds the ambient, by how far past it the backtrace went (a
      // cell's worth: all ambient), first-order upwind inflow.
      const double last_centre = side == 0 ? 0.5 : wall - 0.5;
      forEachIndexInBox<D>(lo, hi, [&](const Index<D>& c) {
        const Vec<D> centre = grid.cellCenter(c);
        for (const Nozzle<D>& nozzle : pouring)
          if (nozzle.holdsCell(centre)) return;
        double g[3] = {0.5, 0.5, 0.5}, departure[3];
        for (int b = 0; b < D; ++b) g[b] = c[b] + 0.5;
        departurePoint(vel, g, cfl, departure);
        const double past = side == 0 ? last_centre - departure[a] : departure[a] - last_centre;
        if (!(past > 0)) return;
        const double t = std::min(1.0, past);
        phi.set(c, static_cast<float>(phi.value(c) + t * (outside - phi.value(c))));
      });
    }
}

template class LevelSetAdvection<2>;
template class LevelSetAdvection<3>;

}  // namespace bubblesim::cpu
