#include "core/io/film_points.h"

#include <cmath>
#include <vector>

#include "core/flow/point_velocity.h"
#include "core/flow/views_of.h"
#include "core/grid/math_constants.h"
#include "core/io/point_grid.h"
#include "core/io/up_axis.h"

namespace bubblesim {
template <int D>
openvdb::points::PointDataGrid::Ptr filmPointGrid(const FilmParticles<D>& film,
                                                  const MacField<D>& velocity,
                                                  const openvdb::math::Transform::Ptr& transform,
                                                  bool z_up) {
  const ConstMacView u = constView(velocity);
  const std::size_t n = film.size();
  std::vector<openvdb::Vec3f> positions(n), velocities(n);
  std::vector<float> thickness(n), surfactant(n), pscale(n);
  std::vector<std::int64_t> ids(film.id.begin(), film.id.end());
  for (std::size_t p = 0; p < n; ++p) {
    const Vec<D>& n_p = film.normal[p];
    const Vec<D> v = n_p.dot(velocityAt<D>(u, film.position[p])) * n_p + film.velocity[p];
    openvdb::Vec3f x(0.0f), w(0.0f);
    for (int a = 0; a < D; ++a) {
      x[a] = static_cast<float>(film.position[p][a]);
      w[a] = static_cast<float>(v[a]);
    }
    positions[p] = toFrameAxes(x, z_up);
    velocities[p] = toFrameAxes(w, z_up);
    thickness[p] = static_cast<float>(film.thickness[p]);
    surfactant[p] = static_cast<float>(film.concentration[p]);
    pscale[p] = static_cast<float>(D == 3 ? std::sqrt(film.area[p] / kPi) : 0.5 * film.area[p]);
  }
  PointGridBuilder points(positions, transform);
  points.add("v", velocities);
  points.add("id", ids);
  points.add("thickness", thickness);
  points.add("surfactant", surfactant);
  points.add("pscale", pscale);
  openvdb::points::PointDataGrid::Ptr grid = points.grid();
  grid->setName("film");
  return grid;
}

template openvdb::points::PointDataGrid::Ptr filmPointGrid<2>(const FilmParticles<2>&,
                                                              const MacField<2>&,
                                                              const openvdb::math::Transform::Ptr&,
                                                              bool);
template openvdb::points::PointDataGrid::Ptr filmPointGrid<3>(const FilmParticles<3>&,
                                                              const MacField<3>&,
                                                              const openvdb::math::Transform::Ptr&,
                                                              bool);

}  // namespace bubblesim
