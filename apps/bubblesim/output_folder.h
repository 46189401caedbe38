// \brief One output folder, one scene, one run at a time (docs/batch.md "The output folder"):
// what `bubblesim run` checks and claims before it writes anything into its --out folder.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "core/scene/scene.h"

namespace bubblesim {

// What the folder already holds from an earlier run: the scene hash and name of its report (or,
// without a report, of its resolved scene), and whether that scene is this one.
struct FolderOwner {
  bool present = false;  // a report.json, scene.resolved.json, or another scene's frames
  bool same_scene = true;
  bool from_outputs = false;  // known only from the frames' or checkpoints' own scene hash
  std::string hash, name;
};

// A JSON file of the output folder (report.json, scene.resolved.json, the lock), or null when it
// is missing, no regular file (a FIFO would block the read), too large or not JSON.
nlohmann::json readFolderJson(const std::string& path);

// Reads `folder`'s report.json (else its scene.resolved.json; else the scene hash in its frames'
// metadata and its checkpoints' headers) and compares it with `scene`. Writes nothing; a
// missing folder has no owner.
FolderOwner folderOwner(const std::string& folder, const Scene& scene);

// Refuses (exit 73) a folder that holds another scene's run unless `force`.
void requireOwnFolder(const std::string& folder, const FolderOwner& owner, bool force);

// <folder>/.bubblesim.lock, held while the run writes: it names the run's pid, host and start.
// A second run on the folder is refused (exit 73); a lock whose pid is gone on this host is
// stale, reported and taken over. Released when the run ends, also by an error or a signal.
class FolderLock {
 public:
  explicit FolderLock(const std::string& folder);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

  static std::string pathIn(const std::string& folder);

 private:
  std::string path_;
};

// With the lock held, for --force over another scene's run: removes its frames and particle
// files (those its report names, and every VDB file whose scene_hash metadata is not `hash`, this
// scene's), its report, resolved scene and checkpoints. Returns the files removed.
int clearOtherScene(const std::string& folder, const std::string& hash);

// Refuses (exit 73) a folder whose checkpoints/ is not a folder, or that holds a folder where a
// checkpoint file would be written (its rename would fail after the frame was simulated).
void requireCheckpointPlaces(const std::string& folder);

// With the lock held: removes the temporary files that killed runs left behind
// (.<name>.tmp.<pid>, here and in checkpoints/). Returns the files removed.
int removeStaleTemporaries(const std::string& folder);

}  // namespace bubblesim
