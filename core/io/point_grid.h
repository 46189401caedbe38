// \brief An OpenVDB PointDataGrid built from world positions (the particle and film files,
// core/io/particle_points.h and film_points.h), with per-point attributes added in the
// positions' order. Positions are stored with the NullCodec: full float, voxel-relative, as the
// solver had them.
#pragma once

#include <vector>

#include <openvdb/openvdb.h>
#include <openvdb/points/PointConversion.h>
#include <openvdb/points/PointDataGrid.h>

namespace bubblesim {

class PointGridBuilder {
 public:
  PointGridBuilder(const std::vector<openvdb::Vec3f>& positions,
                   const openvdb::math::Transform::Ptr& transform) {
    namespace vp = openvdb::points;
    const vp::PointAttributeVector<openvdb::Vec3f> list(positions);
    index_ = openvdb::tools::createPointIndexGrid<openvdb::tools::PointIndexGrid>(list, *transform);
    grid_ = vp::createPointDataGrid<vp::NullCodec, vp::PointDataGrid>(*index_, list, *transform);
  }
  // One value per position, in the positions' order.
  template <typename T>
  void add(const char* name, const std::vector<T>& values) {
    namespace vp = openvdb::points;
    vp::appendAttribute<T>(grid_->tree(), name);
    vp::populateAttribute(grid_->tree(), index_->tree(), name, vp::PointAttributeVector<T>(values));
  }
  openvdb::points::PointDataGrid::Ptr grid() const { return grid_; }

 private:
  openvdb::tools::PointIndexGrid::Ptr index_;
  openvdb::points::PointDataGrid::Ptr grid_;
};

}  // namespace bubblesim
