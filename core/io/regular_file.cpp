#include "core/io/regular_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace bubblesim {
namespace {

// Reads up to `count` bytes from the start of a regular file; false with errno on failure.
bool readStart(const std::string& path, std::string& bytes, std::size_t count) {
  // O_NONBLOCK: should the path turn into a FIFO after the check, open() still returns.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return false;
  bytes.assign(count, '\0');
  std::size_t got = 0;
  int error = 0;
  while (got < count) {
    const ssize_t n = ::read(fd, bytes.data() + got, count - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) error = errno;
    if (n <= 0) break;
    got += static_cast<std::size_t>(n);
  }
  ::close(fd);
  bytes.resize(got);
  errno = error;
  return error == 0;
}

}  // namespace

FileKind fileKind(const std::string& path, std::uint64_t* size) {
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0) return FileKind::kMissing;
  if (S_ISDIR(info.st_mode)) return FileKind::kFolder;
  if (!S_ISREG(info.st_mode)) return FileKind::kOther;
  if (size != nullptr) *size = static_cast<std::uint64_t>(info.st_size);
  return FileKind::kRegular;
}

std::string fileKindProblem(FileKind kind) {
  switch (kind) {
    case FileKind::kMissing:
      return "no such file";
    case FileKind::kFolder:
      return "is a folder";
    case FileKind::kOther:
      return "is not a regular file (a FIFO, a device or a socket)";
    case FileKind::kRegular:
      return "";
  }
  return "";
}

std::string readRegularFile(const std::string& path, std::uint64_t max_bytes) {
  std::uint64_t size = 0;
  const FileKind kind = fileKind(path, &size);
  if (kind != FileKind::kRegular)
    throw FileReadError(FileReadError::Reason::kNotRegular, kind, fileKindProblem(kind));
  if (size > max_bytes)
    throw FileReadError(FileReadError::Reason::kTooLarge, kind,
                        "holds " + std::to_string(size) + " bytes, more than the " +
                            std::to_string(max_bytes) + " such a file can need");
  std::string bytes;
  if (!readStart(path, bytes, static_cast<std::size_t>(size)))
    throw FileReadError(FileReadError::Reason::kUnreadable, kind,
                        std::string("cannot be read: ") + std::strerror(errno));
  if (bytes.size() != size)
    throw FileReadError(FileReadError::Reason::kUnreadable, kind,
                        "shrank while it was read (" + std::to_string(bytes.size()) + " of " +
                            std::to_string(size) + " bytes)");
  return bytes;
}

std::string regularFileStart(const std::string& path, std::size_t count) {
  std::string bytes;
  if (fileKind(path) != FileKind::kRegular || !readStart(path, bytes, count)) return {};
  return bytes;
}

}  // namespace bubblesim
