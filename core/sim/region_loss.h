// \brief A region that loses most of its volume within one stage, with no topology event to say
// why: a tracker failure (e.g. an out-of-band sign vote that made a cluster's bubbles liquid,
// docs/validation.md "Plateau's first law"), reported like a blow-up instead of written out.
#pragma once

#include <cstddef>
#include <vector>

namespace bubblesim {

// Regions of at least kCheckedRegionCells^D cells are checked (a disc or ball of radius 4.5 to
// 5 cells, wider than the band): no substep can empty such an interior, while smaller pieces may
// fade below the grid's resolution.
constexpr double kCheckedRegionCells = 8.0;
// The share of its volume a checked region may lose within one stage.
constexpr double kLargestStageLoss = 0.5;

struct RegionLoss {
  int region = -1;  // -1: none
  double before = 0.0, after = 0.0;
};

// The first region id ≥ 1 (the ambient is not checked) whose volume went from `before` (at
// least kCheckedRegionCells^D cells of `cell_volume`) to under (1 − kLargestStageLoss) of it.
// Regions new in `after` (a split) are not compared.
RegionLoss firstLostRegion(const std::vector<double>& before, const std::vector<double>& after,
                           double cell_volume, int dimension);

}  // namespace bubblesim
