// \brief A region that loses most of its volume within one stage, with no topology event to say
// why: a tracker failure (e.g. an out-of-band sign vote that made a cluster's bubbles liquid,
// docs/validation.md "Plateau's first law"), reported like a blow-up instead of written out.
#pragma once

#include <cstddef>
#include <vector>

namespace bubblesim {

// A region is checked when it has an interior deeper than the band (a cell with φ_i = −band, so
// farther than r_CP from its interface, which moves at most the CFL bound in a substep) and at
// least kCheckedRegionCells^D cells of volume: no stage can empty it. Thin sheets, filaments and
// small pieces may fade below the grid's resolution and are not checked.
constexpr double kCheckedRegionCells = 8.0;
// The share of its volume a checked region may lose within one stage.
constexpr double kLargestStageLoss = 0.5;

struct RegionSize {
  double volume = 0.0;
  bool deep = false;  // a cell of the region lies deeper than the band
};

struct RegionLoss {
  int region = -1;  // -1: none
  double before = 0.0, after = 0.0;
};

// The first region id ≥ 1 (the ambient is not checked), checked in `before`, whose volume fell
// under (1 − kLargestStageLoss) of it in `after`. Regions new in `after` (a split) are not
// compared.
RegionLoss firstLostRegion(const std::vector<RegionSize>& before,
                           const std::vector<RegionSize>& after, double cell_volume, int dimension);

}  // namespace bubblesim
