// The state a run starts from (as `bubblesim run` builds it), for stage tests.
#pragma once

#include "core/regions/initial_interfaces.h"
#include "core/scene/scene.h"
#include "core/sim/sim_state.h"

namespace bubblesim::testing {

// Grid, initial interfaces and zero velocity and curvature of `scene`.
template <int D>
SimState<D> initialState(const Scene& scene) {
  SimState<D> state;
  state.grid = sceneGrid<D>(scene);
  state.interfaces = buildInitialInterfaces<D>(scene, state.grid);
  state.velocity = MacField<D>(state.grid);
  state.interface_curvature = MacField<D>(state.grid);
  return state;
}

}  // namespace bubblesim::testing
