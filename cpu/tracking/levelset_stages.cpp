// \brief The redistance and curvature stages of the standard level-set tracker.
#include <algorithm>
#include <cmath>

#include "cpu/tracking/levelset_tracker.h"
#include "cpu/tracking/region_parallel.h"

namespace bubblesim::cpu {
namespace {

// Shifts each region's φ_i (the ambient's aside) to its rest volume; returns the largest shift
// in cells.
template <int D>
double shiftToRestVolumes(InterfaceState<D>& in, const Grid<D>& grid) {
  double largest = 0.0;
  for (std::size_t id = 1; id < in.phi.size(); ++id) {
    RegionalLevelSet<D>& phi = in.phi[id];
    const double shift = restVolumeShift(phi, grid, in.table[static_cast<int>(id)].rest_volume);
    if (shift == 0.0) continue;
    // Cells clamped at ±band stay there: they say "far from the surface" (and a deep interior
    // is what the region-loss check looks for).
    for (std::size_t n = 0; n < phi.storedCells(); ++n)
      if (std::abs(phi.data()[n]) < phi.band())
        phi.setStored(n, phi.data()[n] + static_cast<float>(shift));
    largest = std::max(largest, std::abs(shift) / grid.dx());
  }
  return largest;
}

// The overlap projection splits a shift of one side of an interface between its two sides, so
// the correction and the projection alternate kCorrectionPasses times (a pass leaves about
// half of the error before it).
constexpr int kCorrectionPasses = 3;

}  // namespace

template <int D>
void LevelSetRedistance<D>::run(SimState<D>& state, double) {
  InterfaceState<D>& in = state.interfaces;
  forEachRegion(
      in.phi.size(), [&](std::size_t id) { return in.phi[id].storedCells(); },
      [&](std::size_t id) { redistance(in.phi[id], state.grid); });
  projectOverlapsAndRebuild(in);
  if (!volume_correction_) return;
  double largest_shift = 0.0;
  for (int pass = 0; pass < kCorrectionPasses; ++pass) {
    largest_shift = std::max(largest_shift, shiftToRestVolumes(in, state.grid));
    projectOverlapsAndRebuild(in);
  }
  diagnostics_ = {{"volume_shift_cells", largest_shift}};
}

template <int D>
void LevelSetCurvature<D>::run(SimState<D>& state, double) {
  computeInterfaceCurvature(state, scheme_);
}

template class LevelSetRedistance<2>;
template class LevelSetRedistance<3>;
template class LevelSetCurvature<2>;
template class LevelSetCurvature<3>;

}  // namespace bubblesim::cpu
