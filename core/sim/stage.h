// \brief One step of the pipeline (docs/architecture.md "The step"): advect particles, particle to
// grid, grid to particle, topology, advect u_G, projection, interfacial flow. Each stage is a
// replaceable strategy the application picks; the Simulation runs them in order and times them.
#pragma once

#include <limits>
#include <map>
#include <string>
#include <vector>

#include "core/sim/sim_state.h"

namespace bubblesim {

// The largest substep a stage allows, and the name of the limit ("cfl", "capillary", ...).
struct TimeStepLimit {
  double dt = std::numeric_limits<double>::infinity();
  std::string name = "frame";
};

template <int D>
class Stage {
 public:
  virtual ~Stage() = default;
  virtual std::string name() const = 0;
  virtual TimeStepLimit limit(const SimState<D>&) const { return {}; }
  // Called once, when the stage joins a simulation (e.g. the MLSLS tracker seeds its particles).
  virtual void initialize(SimState<D>&) {}
  virtual void run(SimState<D>& state, double dt) = 0;
  // Whether run() may change the regions' level sets φ_i; after a stage that does, the
  // Simulation checks that no region was emptied without an event (core/sim/region_loss.h).
  virtual bool changesRegionLevelSets() const { return true; }
  // Whether every region the stage removes or empties is a recorded topology event (merges,
  // bursts, removed fragments): then no region loss is a failure.
  virtual bool recordsRegionChanges() const { return false; }
  // Figures of the last run() for the report (e.g. solver iterations); the frame keeps the
  // largest value over its substeps.
  virtual std::map<std::string, double> diagnostics() const { return {}; }
  // What the stage carries from one substep to the next (beyond SimState), for checkpoints:
  // saveState appends it, loadState reads it back from p (advancing p; StateFormatError past
  // end) once `state` is restored. A stage whose runs depend only on SimState keeps the defaults.
  virtual void saveState(std::vector<char>&) const {}
  virtual void loadState(const SimState<D>& /*state*/, const char*& /*p*/, const char* /*end*/) {}
};

}  // namespace bubblesim
