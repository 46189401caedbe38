#include "core/sim/stage_plan.h"

#include <algorithm>

#include "core/scene/scene_error.h"

namespace bubblesim {

std::vector<PlannedStage> planStages(const Scene& scene) {
  std::vector<PlannedStage> plan;
  const int d = scene.dimension;
  const bool interfaces = scene.regionCount() > 1;
  const bool gravity = std::any_of(scene.gravity.begin(), scene.gravity.begin() + d,
                                   [](double g) { return g != 0; });
  const bool tension = scene.surface_tension > 0 && interfaces;
  // A kinematic scene moves by its prescribed velocity alone: no flow is solved.
  const bool prescribed = scene.velocity.prescribed.has_value();
  const bool initial = scene.velocity.initial.has_value();
  const bool solve = !prescribed && (gravity || tension || initial);
  const bool flow = prescribed || solve;
  const bool viscous = std::any_of(scene.phases.begin(), scene.phases.end(),
                                   [](const Phase& p) { return p.viscosity > 0; });
  const bool levelset = scene.method.tracker == TrackerKind::kLevelSet;
  if (prescribed)
    plan.push_back({"prescribed_velocity", "u_G from /velocity/prescribed at t + dt/2", true});
  if (interfaces && flow) {
    if (levelset) {
      plan.push_back({"advect_interfaces", "the interfaces move (levelset tracker)", true});
      plan.push_back({"redistance", "keeps phi_i signed distances; rebuilds chi_G, phi_G", true});
    } else {
      plan.push_back({"advect_interfaces", "the interfaces move (mlsls particles)", true});
      plan.push_back({"particle_to_grid", "rebuilds phi_i, chi_G and phi_G from particles", true});
      plan.push_back({"grid_to_particle", "corrects and reseeds the particles", true});
    }
  }
  if (tension && solve)
    plan.push_back({"interface_curvature",
                    levelset ? "surface_tension > 0 with interfaces (level-set curvature)"
                             : "surface_tension > 0 with interfaces (MLS curvature)",
                    true});
  if (solve) {
    plan.push_back({"advect_velocity",
                    std::string(toString(scene.method.advection)) + " advection of u_G", true});
    if (viscous) plan.push_back({"viscosity", "a phase has viscosity > 0 (implicit)", true});
    std::string drivers;
    for (const auto& [on, what] :
         {std::pair{gravity, "gravity"}, std::pair{tension, "surface tension"},
          std::pair{initial, "/velocity/initial"}})
      if (on) drivers += (drivers.empty() ? "" : " and ") + std::string(what);
    plan.push_back({"projection", drivers, true});
  }
  return plan;
}

void requireAvailableStages(const Scene& scene) {
  for (const PlannedStage& s : planStages(scene)) {
    if (s.available) continue;
    throw SceneError(
        "/method/tracker",
        "the stage \"" + s.name + "\" is not available in this build (needed: " + s.reason + ")");
  }
}

}  // namespace bubblesim
