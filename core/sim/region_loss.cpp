#include "core/sim/region_loss.h"

#include <algorithm>
#include <cmath>

namespace bubblesim {

RegionLoss firstLostRegion(const std::vector<RegionSize>& before,
                           const std::vector<RegionSize>& after, double cell_volume,
                           int dimension) {
  const double smallest = std::pow(kCheckedRegionCells, dimension) * cell_volume;
  const std::size_t count = std::min(before.size(), after.size());
  for (std::size_t id = 1; id < count; ++id) {
    const RegionSize& b = before[id];
    if (b.deep && b.volume >= smallest && after[id].volume < (1.0 - kLargestStageLoss) * b.volume)
      return {static_cast<int>(id), b.volume, after[id].volume};
  }
  return {};
}

}  // namespace bubblesim
