#include "cpu/topology/topology_stage.h"

#include <algorithm>
#include <string>
#include <tuple>
#include <utility>

#include "core/scene/number_text.h"
#include "core/sim/state_bytes.h"
#include "cpu/topology/free_surface.h"
#include "cpu/topology/region_components.h"
#include "cpu/topology/region_merge.h"
#include "cpu/topology/region_split.h"
#include "cpu/topology/smallest_bubble.h"
#include "cpu/tracking/levelset_tracker.h"

namespace bubblesim::cpu {

namespace {

// The scene region a region descends from by splits.
int sceneAncestor(const RegionTable& table, int id) {
  while (table[id].parent >= 0) id = table[id].parent;
  return id;
}

}  // namespace

template <int D>
void Topology<D>::initialize(SimState<D>& state) {
  if (!settings_.merge_liquids) return;
  for (const auto& pair : touchingLiquids(state.interfaces)) initial_contacts_.insert(pair);
}

// Each rule changes φ_i and leaves χ_G, φ_G stale; the next rule that reads χ_G, and the end of
// the substep, rebuild them once if anything changed since the last rebuild.
template <int D>
void Topology<D>::run(SimState<D>& state, double dt) {
  std::vector<TopologyEvent> events;
  std::size_t rebuilt = 0;  // events χ_G already reflects
  const auto rebuild = [&] {
    if (events.size() == rebuilt) return;
    projectOverlapsAndRebuild(state.interfaces);
    rebuilt = events.size();
  };
  fireScriptedMerges(state, events, rebuild);
  if (settings_.merge_liquids) {
    std::size_t before = 0;
    do {  // a merge can bring further regions into contact
      rebuild();
      before = events.size();
      mergeTouchingLiquids(state, events);
    } while (events.size() != before);
  }
  if (settings_.burst_after > 0) {
    rebuild();
    burstAtTheSurface(state, dt, events);
  }
  if (settings_.split) {
    rebuild();
    splitPieces(state, events);
  }
  rebuild();
  if (!events.empty()) {
    // What the tracker and the flow cached for this substep describes the old regions.
    state.particle_curvature_substep = -1;
    state.face_density_substep = -1;
    for (TopologyEvent& e : events) e.time = state.time + dt;
    state.topology_events.insert(state.topology_events.end(), events.begin(), events.end());
  }
  const auto& rows = state.interfaces.table.rows();
  diagnostics_ = {
      {"regions", static_cast<double>(std::count_if(
                      rows.begin(), rows.end(), [](const RegionInfo& r) { return r.active(); }))}};
}

template <int D>
void Topology<D>::fireScriptedMerges(SimState<D>& state, std::vector<TopologyEvent>& events,
                                     const std::function<void()>& rebuild) {
  const RegionTable& table = state.interfaces.table;
  for (std::size_t i = 0; i < events_.size(); ++i) {
    if (fired_[i] || events_[i].frame != state.frame + 1) continue;
    fired_[i] = 1;
    int a = -1, b = -1;
    if (events_[i].smallest) {
      rebuild();  // the contacts are read from χ_G
      std::tie(a, b) = smallestBubbleAndNeighbour(state.interfaces);
      if (a < 0) continue;  // no bubble touches the smallest
    } else {
      a = table.survivorOf(table.find(events_[i].merge[0]));
      b = table.survivorOf(table.find(events_[i].merge[1]));
    }
    if (a == b) continue;  // already one region
    const std::string reason =
        events_[i].smallest ? events_[i].pointer + ": the smallest bubble" : events_[i].pointer;
    events.push_back(mergeRegions(state, std::min(a, b), std::max(a, b), reason));
  }
}

template <int D>
void Topology<D>::mergeTouchingLiquids(SimState<D>& state,
                                       std::vector<TopologyEvent>& events) const {
  const RegionTable& table = state.interfaces.table;
  for (auto [a, b] : touchingLiquids(state.interfaces)) {
    const int first = sceneAncestor(table, a), second = sceneAncestor(table, b);
    if (initial_contacts_.count({std::min(first, second), std::max(first, second)})) continue;
    a = table.survivorOf(a);
    b = table.survivorOf(b);
    if (a == b) continue;
    if (a > b) std::swap(a, b);
    events.push_back(mergeRegions(state, a, b, "liquids in contact"));
  }
}

template <int D>
void Topology<D>::burstAtTheSurface(SimState<D>& state, double dt,
                                    std::vector<TopologyEvent>& events) {
  const std::vector<char> under = underTheFreeSurface(state.interfaces);
  surface_time_.resize(under.size(), 0.0);
  for (std::size_t id = 1; id < under.size(); ++id) {
    surface_time_[id] = under[id] ? surface_time_[id] + dt : 0.0;
    if (surface_time_[id] < settings_.burst_after) continue;
    events.push_back(
        mergeRegions(state, 0, static_cast<int>(id),
                     "burst at the free surface after " + numberText(surface_time_[id]) + " s"));
    surface_time_[id] = 0.0;
  }
}

template <int D>
void Topology<D>::splitPieces(SimState<D>& state, std::vector<TopologyEvent>& events) const {
  const RegionComponents components = labelRegionComponents(state.interfaces.chi);
  const int regions = state.interfaces.table.size();  // rows added below are whole already
  std::vector<int> pieces(static_cast<std::size_t>(regions), 0);
  for (std::int32_t r : components.region) ++pieces[static_cast<std::size_t>(r)];
  for (int id = 1; id < regions; ++id)
    if (pieces[static_cast<std::size_t>(id)] > 1)
      splitRegion(state, id, components, components.piecesOf(id), settings_.min_fragment_cells,
                  events);
}

template <int D>
void Topology<D>::saveState(std::vector<char>& out) const {
  state_bytes::putVector(out, fired_);
  state_bytes::putVector(out, surface_time_);
}

template <int D>
void Topology<D>::loadState(const SimState<D>&, const char*& p, const char* end) {
  std::vector<char> fired;
  state_bytes::getVector(p, end, fired);
  if (fired.size() != events_.size())
    throw StateFormatError("topology: saved for another number of /events");
  fired_ = std::move(fired);
  state_bytes::getVector(p, end, surface_time_);
}

template class Topology<2>;
template class Topology<3>;

}  // namespace bubblesim::cpu
