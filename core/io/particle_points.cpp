#include "core/io/particle_points.h"

#include <string>

#include <openvdb/points/PointConversion.h>

#include "core/io/up_axis.h"

namespace bubblesim {

template <int D>
openvdb::points::PointDataGrid::Ptr particlePointGrid(
    const std::vector<ParticleSet<D>>& particles, const RegionTable& table,
    const openvdb::math::Transform::Ptr& transform, bool z_up) {
  std::vector<openvdb::Vec3f> positions, normals;
  std::vector<int> regions;
  for (std::size_t id = 0; id < particles.size(); ++id) {
    const ParticleSet<D>& set = particles[id];
    for (std::size_t n = 0; n < set.size(); ++n) {
      openvdb::Vec3f x(0.0f), normal(0.0f);
      for (int a = 0; a < D; ++a) {
        x[a] = static_cast<float>(set.position[n][a]);
        normal[a] = static_cast<float>(set.normal[n][a]);
      }
      positions.push_back(toFrameAxes(x, z_up));
      normals.push_back(toFrameAxes(normal, z_up));
      regions.push_back(static_cast<int>(id));
    }
  }
  namespace vp = openvdb::points;
  const vp::PointAttributeVector<openvdb::Vec3f> position_list(positions);
  const auto index = openvdb::tools::createPointIndexGrid<openvdb::tools::PointIndexGrid>(
      position_list, *transform);
  // NullCodec: positions stay full float (voxel-relative), as the solver had them.
  openvdb::points::PointDataGrid::Ptr grid =
      vp::createPointDataGrid<vp::NullCodec, vp::PointDataGrid>(*index, position_list, *transform);
  vp::appendAttribute<openvdb::Vec3f>(grid->tree(), "N");
  vp::populateAttribute(grid->tree(), index->tree(), "N",
                        vp::PointAttributeVector<openvdb::Vec3f>(normals));
  vp::appendAttribute<int>(grid->tree(), "region");
  vp::populateAttribute(grid->tree(), index->tree(), "region",
                        vp::PointAttributeVector<int>(regions));
  grid->setName("particles");
  grid->insertMeta("region_names", openvdb::StringMetadata(table.namesInIdOrder()));
  return grid;
}

template openvdb::points::PointDataGrid::Ptr particlePointGrid<2>(
    const std::vector<ParticleSet<2>>&, const RegionTable&, const openvdb::math::Transform::Ptr&,
    bool);
template openvdb::points::PointDataGrid::Ptr particlePointGrid<3>(
    const std::vector<ParticleSet<3>>&, const RegionTable&, const openvdb::math::Transform::Ptr&,
    bool);

}  // namespace bubblesim
