#include "apps/bubblesim/output_folder.h"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <iostream>
#include <sstream>
#include <vector>

#include <nlohmann/json.hpp>

#include "apps/bubblesim/commands.h"
#include "apps/bubblesim/exit_codes.h"
#include "apps/bubblesim/message_text.h"
#include "core/io/checkpoint.h"
#include "core/io/disk_space.h"
#include "core/io/regular_file.h"
#include "core/io/vdb_structure.h"
#include "core/scene/scene_parser.h"

namespace bubblesim {
namespace {

std::string hostName() {
  char name[256] = {};
  if (gethostname(name, sizeof name - 1) != 0) return "unknown";
  return name;
}

// The entries of a folder (none when it cannot be read).
std::vector<std::string> entriesOf(const std::string& folder) {
  std::vector<std::string> names;
  if (DIR* dir = opendir(folder.c_str())) {
    while (const dirent* entry = readdir(dir)) names.push_back(entry->d_name);
    closedir(dir);
  }
  return names;
}

std::string baseName(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

bool removeFile(const std::string& path) {
  return std::remove(path.c_str()) == 0;
}

bool endsWith(const std::string& text, const std::string& tail) {
  return text.size() >= tail.size() &&
         text.compare(text.size() - tail.size(), tail.size(), tail) == 0;
}

// The VDB files directly in `folder` that bubblesim wrote for a scene other than `hash` (their
// "scene_hash" metadata says so), with that scene's hash; with `first_only`, the first of them.
std::vector<std::pair<std::string, std::string>> otherScenesFrames(const std::string& folder,
                                                                   const std::string& hash,
                                                                   bool first_only = false) {
  std::vector<std::pair<std::string, std::string>> frames;
  for (const std::string& name : entriesOf(folder)) {
    if (!endsWith(name, ".vdb")) continue;
    const std::string written_for = vdbSceneHash(folder + "/" + name);
    if (written_for.empty() || written_for == hash) continue;
    frames.emplace_back(folder + "/" + name, written_for);
    if (first_only) break;
  }
  return frames;
}

// A temporary a run writes: ".<file>.tmp.<pid>" (core/io/atomic_file.cpp).
bool isTemporaryName(const std::string& name) {
  const std::size_t tmp = name.rfind(".tmp.");
  if (name.size() < 2 || name[0] != '.' || tmp == std::string::npos || tmp < 2) return false;
  const std::string pid = name.substr(tmp + 5);
  return !pid.empty() && pid.find_first_not_of("0123456789") == std::string::npos;
}

// The first scene hash other than `hash` that the folder's frames or checkpoints carry.
std::string otherScenesHash(const std::string& folder, const std::string& hash) {
  for (const auto& checkpoint : listCheckpoints(folder)) {
    const std::string written_for = checkpointSceneHash(checkpoint.second);
    if (written_for.empty() || written_for == hash) continue;
    try {  // the header is unchecked: only a checkpoint that validates names another scene
      if (readCheckpoint(checkpoint.second).scene_hash == written_for) return written_for;
    } catch (const CheckpointError&) {
    }
  }
  const auto frames = otherScenesFrames(folder, hash, /*first_only=*/true);
  return frames.empty() ? std::string() : frames.front().second;
}

// object[key] if it is a string, else "" (a damaged file may hold any type there).
std::string stringField(const nlohmann::json& object, const char* key) {
  return object.is_object() && object.contains(key) && object[key].is_string()
             ? object[key].get<std::string>()
             : std::string();
}

// A report.json bubblesim could have written can be large (a row per frame), not this large.
constexpr std::uint64_t kLargestFolderJson = 256ull << 20;

}  // namespace

nlohmann::json readFolderJson(const std::string& path) {
  try {
    return nlohmann::json::parse(readRegularFile(path, kLargestFolderJson));
  } catch (const std::exception&) {  // missing, a FIFO or a folder, too large, not JSON
    return nullptr;
  }
}

FolderOwner folderOwner(const std::string& folder, const Scene& scene) {
  FolderOwner owner;
  const nlohmann::json report = readFolderJson(folder + "/report.json");
  const nlohmann::json resolved = readFolderJson(folder + "/scene.resolved.json");
  if (report.is_object() && report.contains("scene") && report["scene"].is_object()) {
    owner.present = true;
    const nlohmann::json& described = report["scene"];
    owner.hash = stringField(described, "hash");
    owner.name = stringField(described, "name");
    owner.same_scene = owner.hash == scene.hash;
  } else if (resolved.is_object() && resolved.contains("name")) {
    owner.present = true;  // a run that ended before its first frame's report
    owner.name = stringField(resolved, "name");
    owner.hash = sceneHashOf(resolved);
    owner.same_scene = resolved == scene.resolved;
  }
  if (!owner.present || owner.same_scene) {
    // The frames and checkpoints say whose they are themselves: neither file may be trusted
    // (deleted, damaged, or another scene's file copied in).
    const std::string other = otherScenesHash(folder, scene.hash);
    if (!other.empty()) {
      owner.present = true;
      owner.same_scene = false;
      owner.hash = other;
      owner.name.clear();
      owner.from_outputs = true;
    }
  }
  return owner;
}

void requireOwnFolder(const std::string& folder, const FolderOwner& owner, bool force) {
  if (!owner.present || owner.same_scene || force) return;
  const std::string which = owner.from_outputs
                                ? "scene (hash " + owner.hash +
                                      ", from its frames or checkpoints, whatever report.json "
                                      "and scene.resolved.json say)"
                                : "scene \"" + owner.name + "\"" +
                                      (owner.hash.empty() ? "" : " (hash " + owner.hash + ")");
  throw CommandError{exit_code::kCannotCreate,
                     folder + ": holds the run of another " + which +
                         "; choose another --out, or add --force to remove that run's frames, "
                         "report and checkpoints first"};
}

std::string FolderLock::pathIn(const std::string& folder) {
  return folder + "/.bubblesim.lock";
}

FolderLock::FolderLock(const std::string& folder) : path_(pathIn(folder)) {
  const std::string host = hostName();
  for (int attempt = 0; attempt < 2; ++attempt) {
    const int fd = open(path_.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0644);
    if (fd >= 0) {
      const nlohmann::json lock = {{"pid", static_cast<long>(getpid())},
                                   {"host", host},
                                   {"started", static_cast<long long>(std::time(nullptr))}};
      const std::string text = lock.dump() + "\n";
      const ssize_t n = write(fd, text.data(), text.size());
      const int error = n < 0 ? errno : ENOSPC;  // a short write: the disk is full
      close(fd);
      if (n != static_cast<ssize_t>(text.size())) {
        const std::string reason = writeFailureReason(path_, error);
        removeFile(path_);
        throw CommandError{exit_code::kCannotCreate,
                           path_ + ": cannot write the lock file: " + reason};
      }
      return;
    }
    if (errno != EEXIST)
      throw CommandError{exit_code::kCannotCreate,
                         path_ + ": cannot create the lock file: " + std::strerror(errno)};
    const nlohmann::json held = readFolderJson(path_);
    const long pid = held.is_object() && held.contains("pid") && held["pid"].is_number_integer()
                         ? held["pid"].get<long>()
                         : 0L;
    const std::string holder = stringField(held, "host");
    const bool gone =
        holder == host && pid > 0 && kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
    if (gone && attempt == 0) {
      std::cerr << "bubblesim: warning: "
                << readableMessage(path_ + ": removing the stale lock of pid " +
                                   std::to_string(pid) + " (no such process on " + host + ")")
                << "\n";
      removeFile(path_);
      continue;
    }
    std::ostringstream why;
    why << path_ << ": the folder is in use by another run";
    if (pid > 0) {
      why << " (pid " << pid << " on " << (holder.empty() ? "?" : holder) << ")";
      why << "; wait for it to end, or remove the lock file if that run is gone";
    } else {
      why << " (its lock file names no run: empty or damaged, perhaps by a run killed as it "
             "started); remove the lock file if no run is using the folder";
    }
    throw CommandError{exit_code::kCannotCreate, why.str()};
  }
}

FolderLock::~FolderLock() {
  removeFile(path_);
}

int clearOtherScene(const std::string& folder, const std::string& hash) {
  int removed = 0;
  // Those its own metadata marks as another scene's, also where the report cannot list them.
  for (const auto& [frame, written_for] : otherScenesFrames(folder, hash))
    removed += removeFile(frame) ? 1 : 0;
  const nlohmann::json report = readFolderJson(folder + "/report.json");
  if (report.is_object() && report.contains("frames") && report["frames"].is_array())
    for (const nlohmann::json& row : report["frames"])
      for (const char* key : {"file", "particles_file", "region_ids_file", "film_file"})
        if (row.is_object() && row.contains(key) && row[key].is_string())
          removed += removeFile(folder + "/" + baseName(row[key].get<std::string>())) ? 1 : 0;
  for (const auto& checkpoint : listCheckpoints(folder))
    removed += removeFile(checkpoint.second) ? 1 : 0;
  rmdir(checkpointFolder(folder).c_str());  // when empty now
  for (const char* name : {"report.json", "scene.resolved.json"})
    removed += removeFile(folder + "/" + name) ? 1 : 0;
  return removed;
}

void requireCheckpointPlaces(const std::string& folder) {
  const std::string checkpoints = checkpointFolder(folder);
  const FileKind kind = fileKind(checkpoints);
  if (kind != FileKind::kMissing && kind != FileKind::kFolder)
    throw CommandError{exit_code::kCannotCreate,
                       checkpoints + ": " +
                           (kind == FileKind::kRegular ? "is a file" : fileKindProblem(kind)) +
                           " where the checkpoints' folder goes; remove it or choose another "
                           "--out"};
  for (const auto& [frame, path] : listCheckpoints(folder))
    if (fileKind(path) == FileKind::kFolder)
      throw CommandError{exit_code::kCannotCreate,
                         path + ": is a folder where checkpoint " + std::to_string(frame) +
                             " would be written; remove it or choose another --out"};
}

int removeStaleTemporaries(const std::string& folder) {
  int removed = 0;
  for (const std::string& where : {folder, checkpointFolder(folder)})
    for (const std::string& name : entriesOf(where))
      if (isTemporaryName(name)) removed += removeFile(where + "/" + name) ? 1 : 0;
  return removed;
}

}  // namespace bubblesim
