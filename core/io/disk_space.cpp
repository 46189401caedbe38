#include "core/io/disk_space.h"

#include <sys/statvfs.h>

#include <cerrno>
#include <cstdint>
#include <cstring>

#include "core/io/atomic_file.h"
#include "core/sim/memory_estimate.h"

namespace bubblesim {
namespace {

// Below this much free space a failed write is taken for a full disk: the failing write itself
// filled the file system to its last blocks.
constexpr std::uint64_t kNearlyFullBytes = std::uint64_t{1} << 20;

}  // namespace

std::string diskFullReason(const std::string& path, int error) {
  const std::string folder = parentFolder(path);
  struct statvfs fs {};
  const bool known = ::statvfs(folder.c_str(), &fs) == 0;
  const std::uint64_t free_bytes =
      known ? static_cast<std::uint64_t>(fs.f_bavail) * static_cast<std::uint64_t>(fs.f_frsize) : 0;
  const bool full = error == ENOSPC || error == EDQUOT || (known && free_bytes < kNearlyFullBytes);
  if (full) {
    std::string reason = error == EDQUOT ? "disk quota exceeded" : "no space left on device";
    if (known)
      reason += " (" + formatBytes(static_cast<double>(free_bytes)) +
                " free on the file system of " + folder + ")";
    return reason;
  }
  return "";
}

std::string writeFailureReason(const std::string& path, int error) {
  const std::string full = diskFullReason(path, error);
  if (!full.empty() || error == 0) return full;
  return std::strerror(error);
}

}  // namespace bubblesim
