// \brief Simulation<D>: the step pipeline read top to bottom in advanceFrame(). Substeps by the
// tightest stage limit (the binding one is logged), every stage timed, the state checked for
// NaN/Inf and for regions lost without a topology event after every stage, so a blow-up is
// reported with its frame and stage.
#pragma once

#include <atomic>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/scene/scene.h"
#include "core/sim/region_loss.h"
#include "core/sim/sim_state.h"
#include "core/sim/stage.h"

namespace bubblesim {

// A numerical failure (NaN/Inf, a limit the scene cannot meet); exit code 70, nothing written.
class NumericalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct FrameStats {
  int frame = 0;
  double time = 0.0;
  int substeps = 0;
  std::string dt_limit = "frame";               // the limit that bound the smallest substep
  std::map<std::string, double> stage_seconds;  // wall seconds per stage in this frame
  std::map<std::string, double> diagnostics;    // "<stage>.<figure>": max over the substeps
  bool interrupted = false;                     // stopped by a signal before the frame's end
  std::vector<TopologyEvent> events;            // splits, merges and removals, in order
};

template <int D>
class Simulation {
 public:
  Simulation(const Scene& scene, SimState<D> state);

  void addStage(std::unique_ptr<Stage<D>> stage) {
    stage->initialize(state_);
    stages_.push_back(std::move(stage));
  }
  std::vector<std::string> stageNames() const;
  // The stage named `name` (as in the report), or nullptr.
  const Stage<D>* stage(const std::string& name) const;

  // Advances to the end of the next frame; returns early (interrupted) when *stop becomes true.
  FrameStats advanceFrame(const std::atomic<bool>* stop = nullptr);

  // The whole evolving state (SimState, rest volumes, every stage's saveState) as bytes, and
  // back: loadState restores what saveState wrote for the same scene and stages, so the run
  // continues bit-identically. Throws StateFormatError on bytes that do not fit.
  std::vector<char> saveState() const;
  void loadState(const std::vector<char>& bytes);

  const SimState<D>& state() const { return state_; }
  SimState<D>& state() { return state_; }

 private:
  TimeStepLimit tightestLimit() const;
  // Throws NumericalError once the frame has used /time/max_substeps substeps.
  void requireSubstepAllowed(const FrameStats& stats, const TimeStepLimit& limit,
                             double remaining) const;
  // Runs one stage for dt: timed, its diagnostics kept, the state checked for NaN/Inf and for
  // a region emptied (checkRegionsKept).
  void runStage(Stage<D>& stage, double dt, FrameStats& stats);
  void checkFinite(const std::string& stage) const;
  // Throws NumericalError where a region lost most of its volume in `stage` without a topology
  // event (core/sim/region_loss.h); skipped after a stage that leaves φ_i alone, and after one
  // that records its changes (topology) only takes the new sizes.
  void checkRegionsKept(const Stage<D>& stage);
  std::vector<RegionSize> regionSizes() const;  // per region id, the ambient's left empty

  const Scene& scene_;
  SimState<D> state_;
  std::vector<std::unique_ptr<Stage<D>>> stages_;
  std::vector<RegionSize> region_sizes_;  // per region id after the last stage; empty before any
};

}  // namespace bubblesim
