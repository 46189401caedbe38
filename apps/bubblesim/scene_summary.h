// \brief The resolved-scene summary that `validate` and `info SCENE.json` print: grid, dx,
// regions with their initial volumes, boundaries, the stages the scene needs, time-step limits,
// estimated memory (against --max-memory when > 0) and output size per frame. Building it runs
// every semantic check of the scene.
#pragma once

#include <ostream>

#include "core/io/frame_writer.h"
#include "core/scene/scene.h"

namespace bubblesim {

void printSceneSummary(const Scene& scene, std::ostream& out, double max_memory = 0.0);

// Builds the scene's initial interfaces (so runs the region checks: overlaps, outside the domain)
// and estimates the size of one output frame from them.
FrameSizeEstimate estimateOutputFrame(const Scene& scene);

}  // namespace bubblesim
