// \brief Scene file (or the embedded default) + --set overrides -> a parsed, checked Scene; and
// the variants of a --vary sweep of it (core/scene/sweep.h, docs/batch.md).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "apps/bubblesim/commands.h"
#include "core/scene/scene.h"
#include "core/scene/sweep.h"

namespace bubblesim {

Scene loadScene(const SceneInput& input);

// A scene and its --vary sweep: the base (file + --set) must be a valid scene on its own; each
// variant is the base document with the variant's values and its derived seed, parsed anew.
struct SweepPlan {
  SceneInput input;
  nlohmann::json document;  // file + --set, before parsing (so defaults follow varied values)
  Scene base;
  Sweep sweep;
};

SweepPlan loadSweep(const SceneInput& input, const std::vector<std::string>& vary);
// The variant's scene, parsed; a SceneError names the pointer, and callers label it with
// variantLabel() ("variant 3 (/a=1 /b=x)") together with their own checks of the variant.
Scene variantScene(const SweepPlan& plan, std::size_t index);
std::string variantLabel(const SweepPlan& plan, std::size_t index);
// {"/a": 1, "/b": "x"}: the variant's values by pointer.
nlohmann::json variantValues(const SweepPlan& plan, std::size_t index);

// The variant a job runs: --task-index when given, else SLURM_ARRAY_TASK_ID; CommandError
// (exit 64) when neither is set, either is not a whole number, or it is not below `count`.
std::size_t chooseTaskIndex(const std::string& option, const char* slurm_array_task_id,
                            std::size_t count);

// --max-memory SIZE in bytes (0 when empty); CommandError (exit 64) when it is not a size.
double maxMemoryBytes(const std::string& option);

}  // namespace bubblesim
