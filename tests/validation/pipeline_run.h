// A 2D scene's real pipeline on the CPU, advanced frame by frame, with what the topology and
// emitter tests read from it.
#pragma once

#include <cstddef>
#include <utility>

#include "apps/pipeline/stage_factory.h"
#include "core/regions/region_statistics.h"
#include "core/scene/scene_parser.h"

namespace bubblesim::testing {

struct PipelineRun2D {
  explicit PipelineRun2D(nlohmann::json doc)
      : scene(parseScene(std::move(doc), "t")), pipeline(scene, Device::kCpu) {}
  FrameStats frame() { return pipeline.simulation.advanceFrame(); }
  const SimState<2>& state() const { return pipeline.simulation.state(); }
  const RegionTable& table() const { return state().interfaces.table; }
  // Region `id`'s volume (area) now, by the report's measure.
  double volume(int id) const {
    return regionStatistics(state().interfaces, state().velocity)[static_cast<std::size_t>(id)]
        .volume;
  }
  Scene scene;
  Pipeline<2> pipeline;
};

}  // namespace bubblesim::testing
