#include "core/io/space_reserve.h"

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <utility>

namespace bubblesim {

SpaceReserve::SpaceReserve(std::string folder) : path_(std::move(folder) + "/" + fileName()) {}

SpaceReserve::~SpaceReserve() { release(); }

bool SpaceReserve::ensure(std::uint64_t bytes) {
  if (released_) return false;
  if (bytes <= bytes_) return true;
  const int fd = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) return false;
  const bool grown = ::posix_fallocate(fd, 0, static_cast<off_t>(bytes)) == 0;
  if (grown) bytes_ = bytes;
  ::close(fd);
  return grown;
}

void SpaceReserve::release() {
  if (released_) return;
  released_ = true;
  std::remove(path_.c_str());
  bytes_ = 0;
}

}  // namespace bubblesim
