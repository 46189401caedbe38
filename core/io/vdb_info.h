// \brief `bubblesim info FILE.vdb`: the file's metadata and, per grid, name, class, value type,
// voxel size, active voxels, index and world bounding boxes and metadata; for a point grid the
// number of points and the attribute names.
#pragma once

#include <ostream>
#include <string>

namespace bubblesim {

// Throws InputError when the file is missing, IoError when it is not a readable VDB file.
void describeVdbFile(const std::string& path, std::ostream& out);

}  // namespace bubblesim
