#include "cpu/film/film_flow.h"

#include "core/sim/time_step_limits.h"
#include "cpu/film/surface_kernel.h"

#include <algorithm>
#include <cmath>

namespace bubblesim::cpu {

template <int D>
std::vector<Vec<D>> pressureForces(const SurfaceSph<D>& operators, const std::vector<double>& q) {
  const WendlandC2<D - 1> kernel{operators.support()};
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(operators.size());
  std::vector<Vec<D>> forces(operators.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t p = 0; p < n; ++p) {
    const auto i = static_cast<std::size_t>(p);
    Vec<D> force = Vec<D>::Zero();
    operators.forEachNeighbour(i, [&](std::size_t j, const Vec<D>& offset) {
      const double r = offset.norm();
      if (r > 0.0)  // −(q_i + q_j)∇W_ij with ∇W_ij = −W'(r) x̃_ij / r, towards j
        force += (q[i] + q[j]) * kernel.slope(r) / r * offset;
    });
    forces[i] = force;
  }
  return forces;
}

template <int D>
void accelerateFilm(FilmParticles<D>& film, const SurfaceSph<D>& operators,
                    const FilmFlowConstants<D>& constants, double dt) {
  if (film.empty()) return;
  std::vector<double> q(film.size());  // π_i A_i², π = 2R̄TΓ
  for (std::size_t i = 0; i < film.size(); ++i)
    q[i] = 2.0 * constants.rt * film.concentration[i] * film.area[i] * film.area[i];
  const std::vector<Vec<D>> forces = pressureForces(operators, q);
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(film.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t p = 0; p < n; ++p) {
    const auto i = static_cast<std::size_t>(p);
    const Vec<D>& normal = film.normal[i];
    const Vec<D> marangoni = forces[i] / (constants.density * film.volume[i]);
    const Vec<D> u = film.velocity[i] + dt * (marangoni + constants.gravity);
    film.velocity[i] = u - normal.dot(u) * normal;
  }
}

template <int D>
TimeStepLimit filmTimeStepLimit(const FilmParticles<D>& film, double spacing,
                                const FilmFlowConstants<D>& constants) {
  double fastest = 0.0;
  for (std::size_t p = 0; p < film.size(); ++p)
    fastest = std::max(fastest, filmWaveSpeed(constants.rt, film.concentration[p],
                                              constants.density, film.thickness[p]) +
                                    film.velocity[p].norm());
  TimeStepLimit limit;
  limit.name = "film";
  if (film.empty()) return limit;
  limit.dt = std::min(filmSignalLimit(spacing, fastest),
                      filmGravityLimit(spacing, constants.gravity.norm()));
  return limit;
}

template std::vector<Vec<2>> pressureForces<2>(const SurfaceSph<2>&, const std::vector<double>&);
template std::vector<Vec<3>> pressureForces<3>(const SurfaceSph<3>&, const std::vector<double>&);
template void accelerateFilm<2>(FilmParticles<2>&, const SurfaceSph<2>&,
                                const FilmFlowConstants<2>&, double);
template void accelerateFilm<3>(FilmParticles<3>&, const SurfaceSph<3>&,
                                const FilmFlowConstants<3>&, double);
template TimeStepLimit filmTimeStepLimit<2>(const FilmParticles<2>&, double,
                                            const FilmFlowConstants<2>&);
template TimeStepLimit filmTimeStepLimit<3>(const FilmParticles<3>&, double,
                                            const FilmFlowConstants<3>&);

}  // namespace bubblesim::cpu
