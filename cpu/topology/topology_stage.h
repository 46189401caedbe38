// \brief Stage "topology" (docs/method.md §4 step 4, the paper's §4 topology step), after the
// tracker has rebuilt χ_G: the scripted merges due (/events), liquids of one phase that touch
// merge, and the connected pieces of each region become regions (or are removed, if smaller than
// /method/topology/min_fragment_cells). Every change is a TopologyEvent in the frame's report.
// When nothing changes it labels the pieces and looks for liquid contacts, and writes nothing.
#pragma once

#include <functional>
#include <set>
#include <utility>
#include <vector>

#include "core/scene/scene.h"
#include "core/sim/stage.h"

namespace bubblesim::cpu {

template <int D>
class Topology : public Stage<D> {
 public:
  Topology(const TopologySpec& settings, std::vector<EventSpec> events)
      : settings_(settings), events_(std::move(events)), fired_(events_.size(), 0) {}
  std::string name() const override { return "topology"; }
  bool recordsRegionChanges() const override { return true; }  // each change an event
  // Notes the liquid regions of one phase that touch at the start: a marker region inside a
  // liquid of its own phase (the vortex's disk) is a scene's choice, not a contact to merge.
  void initialize(SimState<D>& state) override;
  void run(SimState<D>& state, double dt) override;
  std::map<std::string, double> diagnostics() const override { return diagnostics_; }
  // Which scripted events have fired, and each bubble's time under the free surface.
  void saveState(std::vector<char>& out) const override;
  void loadState(const SimState<D>& state, const char*& p, const char* end) override;

 private:
  // The scripted merges of the frame being advanced that have not fired yet; `rebuild` brings
  // χ_G up to date with the events so far (a "smallest" merge reads it).
  void fireScriptedMerges(SimState<D>& state, std::vector<TopologyEvent>& events,
                          const std::function<void()>& rebuild);
  // One pass over the liquid contacts of the current χ_G (those of the start excepted).
  void mergeTouchingLiquids(SimState<D>& state, std::vector<TopologyEvent>& events) const;
  // Adds dt to the time each bubble has spent under the free surface (0 when it is not) and
  // merges those past burst_after into the ambient.
  void burstAtTheSurface(SimState<D>& state, double dt, std::vector<TopologyEvent>& events);
  void splitPieces(SimState<D>& state, std::vector<TopologyEvent>& events) const;

  TopologySpec settings_;
  std::vector<EventSpec> events_;
  std::vector<char> fired_;
  std::set<std::pair<int, int>> initial_contacts_;  // scene region ids, a < b
  std::vector<double> surface_time_;                // per region id, s
  std::map<std::string, double> diagnostics_;
};

}  // namespace bubblesim::cpu
