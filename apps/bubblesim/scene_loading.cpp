#include "apps/bubblesim/scene_loading.h"

#include "apps/bubblesim/exit_codes.h"
#include "core/scene/scene_error.h"
#include "core/scene/scene_parser.h"
#include "core/scene/scene_source.h"
#include "core/sim/memory_estimate.h"

namespace bubblesim {
namespace {

nlohmann::json sceneDocument(const SceneInput& input) {
  nlohmann::json document = input.path.empty() ? defaultSceneDocument() : readSceneFile(input.path);
  for (const std::string& assignment : input.overrides) applyOverride(document, assignment);
  return document;
}

std::string fallbackName(const SceneInput& input) {
  return input.path.empty() ? std::string("default") : sceneNameFromPath(input.path);
}

}  // namespace

Scene loadScene(const SceneInput& input) {
  return parseScene(sceneDocument(input), fallbackName(input));
}

SweepPlan loadSweep(const SceneInput& input, const std::vector<std::string>& vary) {
  std::vector<Variation> variations;
  for (const std::string& argument : vary) variations.push_back(parseVariation(argument));
  Sweep sweep(std::move(variations));
  nlohmann::json document = sceneDocument(input);
  Scene base = parseScene(document, fallbackName(input));
  return SweepPlan{input, std::move(document), std::move(base), std::move(sweep)};
}

std::string variantLabel(const SweepPlan& plan, std::size_t index) {
  return "variant " + std::to_string(index) + " (" + plan.sweep.describe(index) + ")";
}

Scene variantScene(const SweepPlan& plan, std::size_t index) {
  return parseScene(plan.sweep.variantDocument(plan.document, plan.base.seed, index),
                    fallbackName(plan.input));
}

nlohmann::json variantValues(const SweepPlan& plan, std::size_t index) {
  nlohmann::json values = nlohmann::json::object();
  const std::vector<std::size_t> pick = plan.sweep.choices(index);
  for (std::size_t k = 0; k < pick.size(); ++k) {
    const Variation& v = plan.sweep.variations()[k];
    values[v.pointer] = v.values[pick[k]];
  }
  return values;
}

std::size_t chooseTaskIndex(const std::string& option, const char* slurm_array_task_id,
                            std::size_t count) {
  const std::string range = count == 1 ? std::string("the only valid index is 0")
                                       : "valid indices are 0-" + std::to_string(count - 1);
  std::string where, text;
  if (!option.empty()) {
    where = "--task-index " + option;
    text = option;
  } else if (slurm_array_task_id != nullptr && *slurm_array_task_id != '\0') {
    text = slurm_array_task_id;
    where = "SLURM_ARRAY_TASK_ID=" + text;
  } else {
    throw CommandError{exit_code::kUsage,
                       "--vary: which variant? Pass --task-index I or run as a Slurm array job "
                       "(SLURM_ARRAY_TASK_ID); the sweep has " +
                           std::to_string(count) + " variants, " + range +
                           " (bubblesim sweep lists them)"};
  }
  const std::optional<long long> index = parseWholeNumber(text);
  if (!index) throw CommandError{exit_code::kUsage, where + ": expected a whole number; " + range};
  if (static_cast<unsigned long long>(*index) >= count)
    throw CommandError{exit_code::kUsage, where + ": out of range; the sweep has " +
                                              std::to_string(count) + " variants, " + range};
  return static_cast<std::size_t>(*index);
}

double maxMemoryBytes(const std::string& option) {
  if (option.empty()) return 0.0;
  const double bytes = parseByteSize(option);
  if (!(bytes > 0))
    throw CommandError{exit_code::kUsage,
                       "--max-memory " + option +
                           ": expected a size in bytes, or with K, M, G or T (powers of 1024, "
                           "as Slurm's --mem), e.g. 8G or 512M"};
  return bytes;
}

}  // namespace bubblesim
