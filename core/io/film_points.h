// \brief The film particles (core/particles/film_particles.h) as one OpenVDB PointDataGrid named
// "film", for renderers' thin-film colours: positions "P" (world space, z = 0 in 2D), the
// velocity "v" (the particle's: the normal part of u_G plus the film's u⊤, m/s; motion blur),
// the stable "id" (int64), "thickness"
// η (m), "surfactant" Γ (mol/m²) and "pscale" (the radius of a disk of the particle's area;
// in 2D half its length), all in the frames' axes (core/io/up_axis.h).
#pragma once

#include <openvdb/openvdb.h>
#include <openvdb/points/PointDataGrid.h>

#include "core/grid/mac_field.h"
#include "core/particles/film_particles.h"

namespace bubblesim {

template <int D>
openvdb::points::PointDataGrid::Ptr filmPointGrid(const FilmParticles<D>& film,
                                                  const MacField<D>& velocity,
                                                  const openvdb::math::Transform::Ptr& transform,
                                                  bool z_up);

}  // namespace bubblesim
