// \brief Files that readers never see half-written: content goes to a hidden temporary file in
// the destination folder and is renamed over the destination (atomic on POSIX).
#pragma once

#include <cstddef>
#include <string>

namespace bubblesim {

// Creates the folder and its parents; throws OutputError (exit 73) naming the path.
void ensureWritableFolder(const std::string& folder);

// The folder `path` lies in: "." for a bare name, "/" for a file at the root.
std::string parentFolder(const std::string& path);

// "<folder>/.<name>.tmp.<pid>" beside `path`.
std::string temporaryPathFor(const std::string& path);

// rename(temporary, path); on failure removes the temporary and throws IoError.
void commitTemporary(const std::string& temporary, const std::string& path);

// kSynced: the file's bytes and its rename reach the disk before this returns (fsync), for files
// a run is resumed from.
enum class Durability { kAtClose, kSynced };

// Writes the bytes to `path` atomically; throws IoError naming the path and, for a full disk,
// saying so with the space left (disk_space.h).
void writeFileAtomically(const std::string& path, const char* data, std::size_t size,
                         Durability durability);
void writeFileAtomically(const std::string& path, const std::string& content);

}  // namespace bubblesim
