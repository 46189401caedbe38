// \brief Reading a file that a user or another program handed over, with care: only a regular
// file is read (a folder, a FIFO, a device or a link to one is named as such: reading /dev/zero
// or a FIFO would never end), and no more bytes than stat() says it holds, up to a stated limit.
// The scene reader, the checkpoint reader and `info` share it.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

namespace bubblesim {

enum class FileKind { kMissing, kFolder, kRegular, kOther };

// What `path` is (links followed); `size` gets a regular file's bytes.
FileKind fileKind(const std::string& path, std::uint64_t* size = nullptr);

// "is a folder", "is not a regular file (a FIFO, a device or a socket)", "no such file": what
// fileKind() found, for a message; empty for a regular file.
std::string fileKindProblem(FileKind kind);

// Why a whole-file read failed (the text says it for a message).
class FileReadError : public std::runtime_error {
 public:
  enum class Reason { kNotRegular, kTooLarge, kUnreadable };
  FileReadError(Reason reason, FileKind kind, const std::string& why)
      : std::runtime_error(why), reason(reason), kind(kind) {}
  Reason reason;
  FileKind kind;
};

// The whole of a regular file of at most `max_bytes` bytes.
std::string readRegularFile(const std::string& path, std::uint64_t max_bytes);

// The first `count` bytes of a regular file (fewer if it is shorter); empty on any problem.
std::string regularFileStart(const std::string& path, std::size_t count);

}  // namespace bubblesim
