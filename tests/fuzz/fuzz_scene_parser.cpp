// \brief libFuzzer target for the scene format (tools/fuzz.sh, docs/reliability.md): any bytes
// go through the same path as `bubblesim validate FILE --set ... --vary ...` up to the parsed
// Scene. A rejection must be a SceneError with a message; any other exception, a crash, a leak or
// a hang is a bug. An accepted scene must resolve to a document that parses to the same hash.
//
// Input: optional leading lines "/pointer=value" (applied as --set, and parsed as --vary lists),
// then the scene text. Files of configs/ are the seed corpus.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "core/scene/scene_error.h"
#include "core/scene/scene_parser.h"
#include "core/scene/scene_source.h"
#include "core/scene/sweep.h"

namespace {

using bubblesim::SceneError;

[[noreturn]] void bug(const char* what, const std::string& detail) {
  std::fprintf(stderr, "fuzz_scene_parser: %s: %s\n", what, detail.c_str());
  std::abort();
}

void requireMessage(const SceneError& e) {
  if (std::string(e.what()).empty()) bug("SceneError without a message", "");
}

void run(const std::string& input) {
  std::vector<std::string> assignments;
  std::size_t start = 0;
  while (start < input.size() && input[start] == '/') {
    const std::size_t end = input.find('\n', start);
    if (end == std::string::npos) break;
    assignments.push_back(input.substr(start, end - start));
    start = end + 1;
  }
  try {
    nlohmann::json document = bubblesim::parseSceneText(input.substr(start), "<fuzz>");
    for (const std::string& a : assignments) bubblesim::applyOverride(document, a);
    std::vector<bubblesim::Variation> variations;
    for (const std::string& a : assignments) variations.push_back(bubblesim::parseVariation(a));
    const bubblesim::Sweep sweep(std::move(variations));
    const bubblesim::Scene scene = bubblesim::parseScene(std::move(document), "fuzz");
    // The resolved scene is a scene, with the same hash (run writes it as scene.resolved.json).
    const std::string text = scene.resolved.dump(2);
    bubblesim::Scene again;
    try {
      again = bubblesim::parseScene(bubblesim::parseSceneText(text, "<resolved>"), "other");
    } catch (const SceneError& e) {
      bug("the resolved scene is rejected", std::string(e.what()) + "\n" + text);
    }
    if (again.hash != scene.hash) bug("the resolved scene hashes differently", text);
    if (sweep.size() > 0 && sweep.size() <= 4)
      for (std::size_t i = 0; i < sweep.size(); ++i) (void)sweep.describe(i);
  } catch (const SceneError& e) {
    requireMessage(e);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    run(std::string(reinterpret_cast<const char*>(data), size));
  } catch (const std::exception& e) {
    bug("an exception that is not a SceneError escaped", e.what());
  } catch (...) {
    bug("a non-standard exception escaped", "");
  }
  return 0;
}
