#include "core/io/checkpoint.h"

#include <dirent.h>
#include <fcntl.h>
#include <unistd.h>
#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>

#include "core/io/atomic_file.h"
#include "core/io/io_error.h"
#include "core/io/regular_file.h"
#include "core/sim/state_bytes.h"

namespace bubblesim {
namespace {

constexpr char kMagic[4] = {'B', 'S', 'C', 'K'};

constexpr std::uint64_t kFnvOffset = 0xcbf29ce484222325ull;

// FNV-1a 64 of `n` bytes, continuing from `h` (kFnvOffset to start).
std::uint64_t fnv1a64(const char* data, std::size_t n, std::uint64_t h = kFnvOffset) {
  for (std::size_t i = 0; i < n; ++i) {
    h ^= static_cast<unsigned char>(data[i]);
    h *= 0x100000001b3ull;
  }
  return h;
}

// Version 3's checksum covers the scene hash and the frame with the payload, so a damaged
// header reads as damaged, not as another scene's checkpoint; version 2's covered the payload.
std::uint64_t checkpointChecksum(std::uint32_t version, const std::string& scene_hash, int frame,
                                 const char* payload, std::size_t size) {
  if (version == 2) return fnv1a64(payload, size);
  std::vector<char> header;  // hashed first, then the payload in place (no copy of a large state)
  state_bytes::putString(header, scene_hash);
  state_bytes::put<std::int32_t>(header, frame);
  return fnv1a64(payload, size, fnv1a64(header.data(), header.size()));
}

}  // namespace

std::string checkpointFolder(const std::string& out) {
  return out + "/checkpoints";
}

std::string checkpointPath(const std::string& out, int frame) {
  char name[32];
  std::snprintf(name, sizeof name, "ckpt.%04d.bin", frame);
  return checkpointFolder(out) + "/" + name;
}

void writeCheckpoint(const std::string& path, const Checkpoint& c) {
  using namespace state_bytes;
  std::vector<char> bytes(kMagic, kMagic + 4);
  put<std::uint32_t>(bytes, kCheckpointVersion);
  putString(bytes, c.scene_hash);
  put<std::int32_t>(bytes, c.frame);
  put<std::uint64_t>(bytes, c.payload.size());
  put<std::uint64_t>(bytes, checkpointChecksum(kCheckpointVersion, c.scene_hash, c.frame,
                                               c.payload.data(), c.payload.size()));
  bytes.insert(bytes.end(), c.payload.begin(), c.payload.end());

  writeFileAtomically(path, bytes.data(), bytes.size(), Durability::kSynced);
}

Checkpoint readCheckpoint(const std::string& path) {
  using namespace state_bytes;
  std::string bytes;
  try {
    // A folder, a FIFO or a link to /dev/zero in a checkpoint's place is not read.
    bytes = readRegularFile(path, std::numeric_limits<std::uint64_t>::max());
  } catch (const FileReadError& e) {
    throw CheckpointError(e.kind == FileKind::kFolder ? "is a folder, not a checkpoint file"
                                                      : e.what());
  }
  const char* p = bytes.data();
  const char* end = p + bytes.size();
  if (bytes.size() < 4 || !std::equal(kMagic, kMagic + 4, p))
    throw CheckpointError("not a bubblesim checkpoint (bad magic)");
  p += 4;
  Checkpoint c;
  try {
    const auto version = get<std::uint32_t>(p, end);
    if (version != kCheckpointVersion && version != kOldestCheckpointVersion)
      throw CheckpointError("format version " + std::to_string(version) + ", this build reads " +
                            std::to_string(kOldestCheckpointVersion) + " to " +
                            std::to_string(kCheckpointVersion));
    c.scene_hash = getString(p, end);
    c.frame = get<std::int32_t>(p, end);
    const auto size = get<std::uint64_t>(p, end);
    const auto checksum = get<std::uint64_t>(p, end);
    if (size != static_cast<std::uint64_t>(end - p))
      throw CheckpointError("truncated or padded: payload of " +
                            std::to_string(static_cast<std::uint64_t>(end - p)) + " bytes, " +
                            std::to_string(size) + " expected");
    if (checkpointChecksum(version, c.scene_hash, c.frame, p, static_cast<std::size_t>(size)) !=
        checksum)
      throw CheckpointError("checksum mismatch (damaged)");
    c.payload.assign(p, end);
  } catch (const StateFormatError&) {
    throw CheckpointError("truncated header");
  }
  return c;
}

std::string checkpointSceneHash(const std::string& path) {
  using namespace state_bytes;
  constexpr std::size_t kHeaderStart = 4 + 4 + 8 + 64;  // magic, version, length, a hash
  const std::string start = regularFileStart(path, kHeaderStart);
  const char* p = start.data();
  const char* end = p + start.size();
  if (start.size() < 8 || !std::equal(kMagic, kMagic + 4, p)) return {};
  p += 8;
  try {
    return getString(p, end);
  } catch (const StateFormatError&) {
    return {};
  }
}

std::vector<std::pair<int, std::string>> listCheckpoints(const std::string& out) {
  std::vector<std::pair<int, std::string>> found;
  const std::string folder = checkpointFolder(out);
  DIR* dir = ::opendir(folder.c_str());
  if (!dir) return found;
  while (const dirent* entry = ::readdir(dir)) {
    const std::string name = entry->d_name;
    int frame = 0;
    char tail = 0;
    if (name.size() > 9 && name.compare(0, 5, "ckpt.") == 0 &&
        name.compare(name.size() - 4, 4, ".bin") == 0 &&
        std::sscanf(name.c_str(), "ckpt.%d.bi%c", &frame, &tail) == 2 && tail == 'n')
      found.emplace_back(frame, folder + "/" + name);
  }
  ::closedir(dir);
  std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return a > b; });
  return found;
}

void pruneCheckpoints(const std::string& out, int keep) {
  const auto found = listCheckpoints(out);
  for (std::size_t i = static_cast<std::size_t>(std::max(keep, 0)); i < found.size(); ++i)
    std::remove(found[i].second.c_str());
}

}  // namespace bubblesim
