#include "core/sim/region_loss.h"

#include <algorithm>
#include <cmath>

namespace bubblesim {

RegionLoss firstLostRegion(const std::vector<double>& before, const std::vector<double>& after,
                           double cell_volume, int dimension) {
  const double smallest = std::pow(kCheckedRegionCells, dimension) * cell_volume;
  const std::size_t count = std::min(before.size(), after.size());
  for (std::size_t id = 1; id < count; ++id)
    if (before[id] >= smallest && after[id] < (1.0 - kLargestStageLoss) * before[id])
      return {static_cast<int>(id), before[id], after[id]};
  return {};
}

}  // namespace bubblesim
