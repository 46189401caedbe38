#include "core/io/particle_points.h"

#include <string>

#include "core/io/point_grid.h"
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
  PointGridBuilder points(positions, transform);
  points.add("N", normals);
  points.add("region", regions);
  openvdb::points::PointDataGrid::Ptr grid = points.grid();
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
