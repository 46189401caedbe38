// \brief Split (docs/method.md §4 step 4, the paper's §4): the connected pieces of a region's χ_G
// become regions of their own. The largest piece keeps the region; each other piece becomes a new
// region (RegionTable::addChild) with its part of φ_i, the particles in its cells and its share of
// the rest volume; a piece of fewer than `min_fragment_cells` cells is removed as unresolved (its
// cells go to the neighbouring regions, its volume is in the event).
#pragma once

#include <vector>

#include "core/regions/topology_event.h"
#include "core/sim/sim_state.h"
#include "cpu/topology/region_components.h"

namespace bubblesim::cpu {

// Splits region `id`, whose pieces (largest first, RegionComponents::piecesOf) are `pieces`;
// appends the events. χ_G and φ_G are the caller's to rebuild (projectOverlapsAndRebuild).
template <int D>
void splitRegion(SimState<D>& state, int id, const RegionComponents& components,
                 const std::vector<std::int32_t>& pieces, int min_fragment_cells,
                 std::vector<TopologyEvent>& events);

}  // namespace bubblesim::cpu
