// \brief `bubblesim info FILE.vdb`: the file's metadata and, per grid, name, class, value type,
// voxel size, active voxels, index and world bounding boxes and metadata; for a point grid the
// number of points and the attribute names. The file's structure is walked first
// (vdb_structure.h); OpenVDB then reads it in a child process with bounded memory and CPU time
// (isolated_call.h), so a damaged grid that crashes OpenVDB is a one-line IoError.
#pragma once

#include <ostream>
#include <string>

namespace bubblesim {

// Throws InputError when the file is missing or a folder, IoError when it is not a readable VDB
// file (messages quote at most 200 characters of what the file holds).
void describeVdbFile(const std::string& path, std::ostream& out);

}  // namespace bubblesim
