// \brief The frames' up axis (/output/up_axis, docs/rendering.md): with "z" the scene's y becomes
// world z by a quarter turn about x, (x, y, z) -> (x, -z, y), applied in the frames' transform
// (level sets keep their voxels) and to the vectors and points written in world space (vel, the
// particle file's P and N).
#pragma once

#include <openvdb/openvdb.h>

namespace bubblesim {

template <typename V>
V toFrameAxes(const V& v, bool z_up) {
  return z_up ? V(v.x(), -v.z(), v.y()) : v;
}

}  // namespace bubblesim
