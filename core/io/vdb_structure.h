// \brief A structural check of an OpenVDB file before OpenVDB reads it: the header, the file's
// metadata and every grid descriptor are walked with each length and offset bounded by the
// file's size, so a damaged, truncated or random file is refused at once with the byte where it
// goes wrong, instead of OpenVDB sizing a buffer from garbage (which hung `bubblesim info` and
// grew it to gigabytes). Files of the versions this project writes (OpenVDB file format 222 to
// 224) are walked fully; older ones get only the magic-number check.
#pragma once

#include <string>

namespace bubblesim {

// Whether `path` is a regular file that starts with OpenVDB's magic number (what `info` goes by,
// not the file's extension).
bool startsWithVdbMagic(const std::string& path);

// The "scene_hash" file metadata bubblesim writes into its frames (core/io/frame_writer.cpp), read
// with the same bounds; empty for a file that has none, is not a VDB file or is damaged.
std::string vdbSceneHash(const std::string& path);

// Throws IoError ("<path>: not a readable OpenVDB file (<why>)") on the first problem.
void checkVdbStructure(const std::string& path);

}  // namespace bubblesim
