// \brief Room kept on the output folder's file system for the last word of a run: a hidden file
// of allocated blocks (a ballast) that is given up when a write fails, so that report.json can
// still say "failed: ... no space left on device" on a disk that a frame filled.
#pragma once

#include <cstdint>
#include <string>

namespace bubblesim {

class SpaceReserve {
 public:
  explicit SpaceReserve(std::string folder);
  ~SpaceReserve();  // gives the room back
  SpaceReserve(const SpaceReserve&) = delete;
  SpaceReserve& operator=(const SpaceReserve&) = delete;

  // Holds at least `bytes` (allocated with posix_fallocate); false when the file system is too
  // full to grow it, which keeps what it had. False after release().
  bool ensure(std::uint64_t bytes);
  // Frees the room for the writes that follow.
  void release();
  std::uint64_t bytes() const { return bytes_; }
  static const char* fileName() { return ".bubblesim.reserve"; }

 private:
  std::string path_;
  std::uint64_t bytes_ = 0;
  bool released_ = false;
};

}  // namespace bubblesim
