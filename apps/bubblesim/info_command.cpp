// \brief `bubblesim info FILE.vdb|SCENE.json`: what a frame file holds, or a scene's summary.
#include <cctype>
#include <iostream>
#include <sstream>

#include "apps/bubblesim/commands.h"
#include "apps/bubblesim/exit_codes.h"
#include "apps/bubblesim/scene_loading.h"
#include "apps/bubblesim/scene_summary.h"
#include "core/io/vdb_info.h"
#include "core/io/vdb_structure.h"
#include "core/sim/memory_estimate.h"

namespace bubblesim {

namespace {

bool hasVdbExtension(const std::string& path) {
  if (path.size() < 4) return false;
  std::string extension = path.substr(path.size() - 4);
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return extension == ".vdb";
}

}  // namespace

// A VDB file by its magic number or its extension (.vdb, .VDB); anything else is read as a scene.
int infoCommand(const std::string& path) {
  if (startsWithVdbMagic(path) || hasVdbExtension(path)) {
    describeVdbFile(path, std::cout);
    return exit_code::kOk;
  }
  const Scene scene = loadScene(SceneInput{path, {}});
  requireHostMemory(scene);
  std::ostringstream summary;  // printed only once every check has passed
  printSceneSummary(scene, summary);
  std::cout << summary.str();
  return exit_code::kOk;
}

}  // namespace bubblesim
