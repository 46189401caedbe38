#include "core/sim/time_step_limits.h"

#include <cmath>
#include <limits>
#include <sstream>

#include "core/grid/math_constants.h"
#include "core/regions/region_table.h"
#include "core/scene/parameters.h"
#include "core/scene/scene.h"
#include "core/scene/scene_error.h"

namespace bubblesim {

TimeStepLimit advectiveLimit(double cfl, double dx, double max_speed) {
  TimeStepLimit limit;
  if (max_speed > 0) {
    limit.dt = cfl * dx / max_speed;
    limit.name = "cfl";
  }
  return limit;
}

// The limit is smallest for the lightest pair of each kind: two gases (k = 2), two liquids, or a
// liquid and a gas (k = 1). So the two lightest gases and the two lightest liquids are the only
// candidates, found in one pass instead of over every pair of thousands of regions.
TimeStepLimit capillaryLimit(const RegionTable& table, double surface_tension, double dx) {
  TimeStepLimit limit;
  if (!(surface_tension > 0)) return limit;
  constexpr double kNone = std::numeric_limits<double>::infinity();
  double gas[2] = {kNone, kNone}, liquid[2] = {kNone, kNone};
  for (int i = 0; i < table.size(); ++i) {
    double* lightest = table[i].kind == PhaseKind::kGas ? gas : liquid;
    const double rho = table[i].density;
    if (rho < lightest[0]) {
      lightest[1] = lightest[0];
      lightest[0] = rho;
    } else if (rho < lightest[1]) {
      lightest[1] = rho;
    }
  }
  const auto consider = [&](double a, double b, double k) {
    if (a == kNone || b == kNone) return;
    const double dt = std::sqrt((a + b) * dx * dx * dx / (4.0 * kPi * k * surface_tension));
    if (dt < limit.dt) {
      limit.dt = dt;
      limit.name = "capillary";
    }
  };
  consider(gas[0], gas[1], 2.0);
  consider(liquid[0], liquid[1], 1.0);
  consider(liquid[0], gas[0], 1.0);
  return limit;
}

RegionTable regionsOfTheRun(const Scene& scene) {
  RegionTable table(scene);
  for (const EmitterSpec& e : scene.emitters)
    for (int k = 0; k < 2; ++k)
      table.addEmitted(e.name, e.phase, scene.phases[static_cast<std::size_t>(e.phase)]);
  return table;
}

TimeStepLimit filmStartLimit(const Scene& scene) {
  TimeStepLimit limit;
  if (!scene.interfacial_flow) return limit;
  const InterfacialFlowSpec& film = *scene.interfacial_flow;
  const double spacing = film.spacing * scene.domain.dx;
  double g2 = 0.0;
  for (int a = 0; a < scene.dimension; ++a)
    g2 += scene.gravity[static_cast<std::size_t>(a)] * scene.gravity[static_cast<std::size_t>(a)];
  limit.name = "film";
  limit.dt = std::min(filmSignalLimit(spacing, filmWaveSpeed(film.rt(), film.surfactant,
                                                             film.density, film.thickness)),
                      filmGravityLimit(spacing, std::sqrt(g2)));
  return limit;
}

void requireFeasibleSubsteps(const Scene& scene) {
  // A kinematic scene runs no surface tension; a film limits it all the same.
  TimeStepLimit binding = filmStartLimit(scene);
  if (!scene.velocity.prescribed) {
    const TimeStepLimit capillary =
        capillaryLimit(regionsOfTheRun(scene), scene.surface_tension, scene.domain.dx);
    if (capillary.dt < binding.dt) binding = capillary;
  }
  if (!std::isfinite(binding.dt)) return;
  const double frame_dt = 1.0 / scene.time.fps;
  const double needed = std::ceil(frame_dt / binding.dt * (1 - 1e-9));
  if (needed <= scene.time.max_substeps) return;
  // Suggest only values the scene format accepts: past them the grid is too fine for the
  // surface tension at any frame rate.
  const double substeps_limit = param::kMaxSubsteps.maximum.value;
  const double fps_needed = frame_dt / binding.dt * scene.time.fps / scene.time.max_substeps;
  std::ostringstream msg;
  if (binding.name == "film")
    msg << "the film limit (dt = " << binding.dt << " s: its Marangoni wave at "
        << "/interfacial_flow/surfactant and thickness, or gravity, at a spacing of "
        << scene.interfacial_flow->spacing * scene.domain.dx << " m) needs " << needed
        << " substeps per frame of 1/fps = " << frame_dt << " s; ";
  else
    msg << "the capillary limit (dt = " << binding.dt << " s at surface_tension "
        << scene.surface_tension << ", dx " << scene.domain.dx << ") needs " << needed
        << " substeps per frame of 1/fps = " << frame_dt << " s; ";
  if (needed <= substeps_limit) msg << "raise /time/max_substeps to " << needed;
  if (fps_needed <= param::kFps.maximum.value)
    msg << (needed <= substeps_limit ? ", or " : "") << "raise /time/fps to " << fps_needed
        << " or more";
  if (needed > substeps_limit && fps_needed > param::kFps.maximum.value)
    msg << "no /time/max_substeps (at most " << substeps_limit << ") or /time/fps (at most "
        << param::kFps.maximum.value << ") can hold it: coarsen /domain/resolution"
        << (binding.name == "film" ? " or /interfacial_flow/spacing"
                                   : " or lower /surface_tension");
  throw SceneError("/time/max_substeps", msg.str());
}

}  // namespace bubblesim
