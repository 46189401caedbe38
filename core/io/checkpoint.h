// \brief Checkpoint files `<out>/checkpoints/ckpt.<frame:04d>.bin` (docs/batch.md "Checkpoint and
// resume"): the magic "BSCK", a format version, the scene hash, the frame, the payload size and
// the FNV-1a 64 checksum of the scene hash, frame and payload, then the payload
// (Simulation<D>::saveState). Written to a temporary file, fsync'ed and renamed into place, so a
// reader or a resumed run never sees half a file.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace bubblesim {

// 2: the region table is saved whole (names, parents, merges), for the topology stage.
// 3: the checksum covers the scene hash and the frame too. Version 2 files are still read.
constexpr std::uint32_t kCheckpointVersion = 3;
constexpr std::uint32_t kOldestCheckpointVersion = 2;

// A checkpoint that cannot be used: bad magic or version, truncated, wrong checksum.
class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Checkpoint {
  int frame = 0;
  std::string scene_hash;
  std::vector<char> payload;
};

std::string checkpointFolder(const std::string& out);
std::string checkpointPath(const std::string& out, int frame);

// Atomic and durable (temporary file, fsync, rename); throws IoError naming the path.
void writeCheckpoint(const std::string& path, const Checkpoint& checkpoint);

// Reads and validates; throws CheckpointError saying what is wrong (the path is the caller's).
Checkpoint readCheckpoint(const std::string& path);

// The scene hash in a checkpoint's header, read without the rest of the file (unchecked: a
// hint of whose checkpoint it is); empty when the file is no checkpoint.
std::string checkpointSceneHash(const std::string& path);

// (frame, path) of every ckpt.<frame>.bin in <out>/checkpoints, newest (highest frame) first.
std::vector<std::pair<int, std::string>> listCheckpoints(const std::string& out);

// Removes all but the `keep` newest checkpoints.
void pruneCheckpoints(const std::string& out, int keep);

}  // namespace bubblesim
