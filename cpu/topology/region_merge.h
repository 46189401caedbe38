// \brief Merge (docs/method.md §4 step 4, the paper's §4): region `absorbed` becomes part of region
// `kept`. φ_kept = min(φ_kept, φ_absorbed, ½(φ_kept + φ_absorbed − Δx)) over both boxes: the
// union, with a film of another region thinner than one cell between them filled (the rupture).
// The particles of either that lie within one cell of the other sampled the shared interface and
// are deleted; the rest join `kept`. The rest volumes add up; `absorbed` keeps its row, empty,
// with merged_into = kept.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "core/regions/topology_event.h"
#include "core/sim/sim_state.h"

namespace bubblesim::cpu {

// χ_G and φ_G are the caller's to rebuild (projectOverlapsAndRebuild).
template <int D>
TopologyEvent mergeRegions(SimState<D>& state, int kept, int absorbed, std::string reason);

// Pairs (a < b) of regions of the same liquid phase that share a cell face: a droplet meeting
// its bath. Gas regions never merge by contact (foam).
template <int D>
std::vector<std::pair<int, int>> touchingLiquids(const InterfaceState<D>& interfaces);

}  // namespace bubblesim::cpu
