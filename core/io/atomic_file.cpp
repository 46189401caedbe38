#include "core/io/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <cerrno>
#include <cstdio>
#include <cstring>

#include "core/io/disk_space.h"
#include "core/io/io_error.h"

namespace bubblesim {

void ensureWritableFolder(const std::string& folder) {
  if (folder.empty()) throw OutputError("output folder: empty path");
  std::string partial;
  std::size_t pos = 0;
  while (pos != std::string::npos) {
    pos = folder.find('/', pos + 1);
    partial = folder.substr(0, pos);
    if (partial.empty()) continue;
    struct stat info {};
    if (stat(partial.c_str(), &info) == 0) {
      if (!S_ISDIR(info.st_mode))
        throw OutputError(folder + ": cannot create output folder: " + partial +
                          " exists and is not a folder");
      continue;
    }
    if (mkdir(partial.c_str(), 0775) != 0 && errno != EEXIST)
      throw OutputError(folder + ": cannot create output folder: " + std::strerror(errno));
  }
  if (access(folder.c_str(), W_OK | X_OK) != 0)
    throw OutputError(folder + ": output folder is not writable: " + std::strerror(errno));
}

std::string parentFolder(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

std::string temporaryPathFor(const std::string& path) {
  const auto slash = path.find_last_of('/');
  const std::string folder = slash == std::string::npos ? "" : path.substr(0, slash + 1);
  const std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  return folder + "." + name + ".tmp." + std::to_string(getpid());
}

void commitTemporary(const std::string& temporary, const std::string& path) {
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    std::remove(temporary.c_str());
    throw IoError(path + ": cannot move the finished file into place: " + reason);
  }
}

namespace {

// Writes all of `content` to `fd` (and syncs it when `durable`), then closes it; returns 0 or
// the errno of the failing call.
int writeAllAndClose(int fd, const char* data, std::size_t size, bool durable) {
  std::size_t done = 0;
  int error = 0;
  while (done < size && error == 0) {
    const ssize_t n = ::write(fd, data + done, size - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) error = errno;
    else if (n == 0) error = ENOSPC;
    else done += static_cast<std::size_t>(n);
  }
  if (error == 0 && durable && ::fsync(fd) != 0) error = errno;
  if (::close(fd) != 0 && error == 0) error = errno;
  return error;
}

// The rename itself durable: best effort.
void syncFolderOf(const std::string& path) {
  const int dir = ::open(parentFolder(path).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
}

}  // namespace

void writeFileAtomically(const std::string& path, const char* data, std::size_t size,
                         Durability durability) {
  const bool durable = durability == Durability::kSynced;
  const std::string temporary = temporaryPathFor(path);
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw IoError(path + ": cannot write: " + writeFailureReason(path, errno));
  const int error = writeAllAndClose(fd, data, size, durable);
  if (error != 0) {
    const std::string reason = writeFailureReason(path, error);  // before the space is freed
    std::remove(temporary.c_str());
    throw IoError(path + ": write failed: " + reason);
  }
  commitTemporary(temporary, path);
  if (durable) syncFolderOf(path);
}

void writeFileAtomically(const std::string& path, const std::string& content) {
  writeFileAtomically(path, content.data(), content.size(), Durability::kAtClose);
}

}  // namespace bubblesim
