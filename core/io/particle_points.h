// \brief The MLSLS particles E_i of every region (docs/method.md §2) as one OpenVDB PointDataGrid
// named "particles": positions (world space, z = 0 in 2D), the outward unit normal "N" and the
// region id "region" per point (Houdini reads "N" as the point normal); positions and normals in
// the frames' axes (z_up: core/io/up_axis.h, the transform's own rotation). The grid's metadata
// "region_names" lists the region names in id order, comma-separated.
#pragma once

#include <vector>

#include <openvdb/openvdb.h>
#include <openvdb/points/PointDataGrid.h>

#include "core/particles/particle_set.h"
#include "core/regions/region_table.h"

namespace bubblesim {

template <int D>
openvdb::points::PointDataGrid::Ptr particlePointGrid(
    const std::vector<ParticleSet<D>>& particles, const RegionTable& table,
    const openvdb::math::Transform::Ptr& transform, bool z_up);

}  // namespace bubblesim
