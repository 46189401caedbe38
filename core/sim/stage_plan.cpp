#include "core/sim/stage_plan.h"

#include <algorithm>
#include <stdexcept>

namespace bubblesim {
namespace {

// Why the scene moves: the physics switched on, from which the needs-rules follow.
struct SceneNeeds {
  bool prescribed = false;  // a kinematic scene moves by its prescribed velocity alone
  bool track = false;       // interfaces exist and something moves them
  bool curvature = false;   // surface tension on interfaces, in a solved flow
  bool solve = false;       // the flow is solved (gravity, surface tension or an initial u_G)
  bool viscous = false;
  std::string drivers;  // what drives the solved flow, for the projection's reason
};

SceneNeeds sceneNeeds(const Scene& scene) {
  SceneNeeds needs;
  // An emitter's bubbles are interfaces the scene will have.
  const bool interfaces = scene.regionCount() > 1 || !scene.emitters.empty();
  const bool gravity = std::any_of(scene.gravity.begin(), scene.gravity.begin() + scene.dimension,
                                   [](double g) { return g != 0; });
  const bool tension = scene.surface_tension > 0 && interfaces;
  const bool initial = scene.velocity.initial.has_value();
  const bool inflow = !scene.sources.empty();
  needs.prescribed = scene.velocity.prescribed.has_value();
  needs.solve = !needs.prescribed && (gravity || tension || initial || inflow);
  needs.track = interfaces && (needs.prescribed || needs.solve);
  needs.curvature = tension && needs.solve;
  needs.viscous = needs.solve && std::any_of(scene.phases.begin(), scene.phases.end(),
                                             [](const Phase& p) { return p.viscosity > 0; });
  for (const auto& [on, what] :
       {std::pair{gravity, "gravity"}, std::pair{tension, "surface tension"},
        std::pair{initial, "/velocity/initial"}, std::pair{inflow, "/sources"}})
    if (on) needs.drivers += (needs.drivers.empty() ? "" : " and ") + std::string(what);
  return needs;
}

// The stages each tracker supplies (docs/method.md §4): those that move the interfaces and
// rebuild χ_G, φ_G from them, with their reasons, and what its interface_curvature is. The
// pipeline runs them in kStages' order.
struct TrackerStage {
  StageId id;
  const char* reason;
};
struct TrackerRow {
  TrackerKind tracker;
  std::vector<TrackerStage> interfaces;
  const char* curvature;
};
const std::vector<TrackerRow>& trackerRows() {
  static const std::vector<TrackerRow> rows = {
      {TrackerKind::kLevelSet,
       {{StageId::kAdvectInterfaces, "the interfaces move (levelset tracker)"},
        {StageId::kRedistance, "keeps phi_i signed distances; rebuilds chi_G, phi_G"}},
       "surface_tension > 0 with interfaces (level-set curvature)"},
      {TrackerKind::kMlsls,
       {{StageId::kAdvectInterfaces, "the interfaces move (mlsls particles)"},
        {StageId::kParticleToGrid, "rebuilds phi_i, chi_G and phi_G from particles"},
        {StageId::kGridToParticle, "corrects and reseeds the particles"}},
       "surface_tension > 0 with interfaces (MLS curvature)"},
  };
  return rows;
}

const TrackerRow& trackerRow(TrackerKind tracker) {
  for (const TrackerRow& row : trackerRows())
    if (row.tracker == tracker) return row;
  throw std::logic_error("a tracker without its stages");
}

// The reason the scene needs stage `id`, or "" where it does not.
using NeedsRule = std::string (*)(StageId id, const Scene& scene, const SceneNeeds& needs);

std::string trackerStage(StageId id, const Scene& scene, const SceneNeeds& needs) {
  if (!needs.track) return "";
  for (const TrackerStage& s : trackerRow(scene.method.tracker).interfaces)
    if (s.id == id) return s.reason;
  return "";
}

// Two regions (the ambient included) of one liquid phase: liquid contact can merge them.
bool sharesALiquid(const Scene& scene) {
  for (int a = 0; a < scene.regionCount(); ++a)
    for (int b = a + 1; b < scene.regionCount(); ++b)
      if (scene.region(a).phase == scene.region(b).phase &&
          scene.phaseOf(a).kind == PhaseKind::kLiquid)
        return true;
  return false;
}

// A gas ambient and a gas region (or an emitter of bubbles): a bubble can burst into the air.
bool canBurst(const Scene& scene) {
  if (scene.phaseOf(0).kind != PhaseKind::kGas) return false;
  if (!scene.emitters.empty()) return true;
  for (int id = 1; id < scene.regionCount(); ++id)
    if (scene.phaseOf(id).kind == PhaseKind::kGas) return true;
  return false;
}

// The topology stage runs where one of its rules can act (docs/method.md §4 step 4).
std::string topologyStage(StageId, const Scene& scene, const SceneNeeds& needs) {
  const TopologySpec& t = scene.method.topology;
  if (!needs.track) return "";
  std::string what;
  for (const auto& [on, rule] :
       {std::pair{t.split, "pieces of a region become regions"},
        std::pair{t.merge_liquids && sharesALiquid(scene),
                  "regions of one liquid merge on contact"},
        std::pair{t.burst_after > 0 && canBurst(scene), "bubbles burst at the free surface"},
        std::pair{!scene.events.empty(), "/events"}})
    if (on) what += (what.empty() ? "" : "; ") + std::string(rule);
  return what;
}

struct StageRow {
  StageId id;
  const char* name;  // in the run report
  NeedsRule needs;
};

// The pipeline, in order: one row per StageId.
const StageRow kStages[] = {
    {StageId::kLiquidSources, "liquid_sources",
     [](StageId, const Scene& s, const SceneNeeds&) -> std::string {
       return s.sources.empty() ? "" : "/sources pour liquid in";
     }},
    {StageId::kPrescribedVelocity, "prescribed_velocity",
     [](StageId, const Scene&, const SceneNeeds& n) -> std::string {
       return n.prescribed ? "u_G from /velocity/prescribed at t + dt/2" : "";
     }},
    {StageId::kAdvectInterfaces, "advect_interfaces", trackerStage},
    {StageId::kRedistance, "redistance", trackerStage},
    {StageId::kParticleToGrid, "particle_to_grid", trackerStage},
    {StageId::kGridToParticle, "grid_to_particle", trackerStage},
    {StageId::kTopology, "topology", topologyStage},
    {StageId::kEmitBubbles, "emit_bubbles",
     [](StageId, const Scene& s, const SceneNeeds&) -> std::string {
       return s.emitters.empty() ? "" : "/emitters release bubbles";
     }},
    {StageId::kInterfacialFlow, "interfacial_flow",
     [](StageId, const Scene& s, const SceneNeeds&) -> std::string {
       return s.interfacial_flow ? "/interfacial_flow: film particles on the interfaces" : "";
     }},
    {StageId::kInterfaceCurvature, "interface_curvature",
     [](StageId, const Scene& s, const SceneNeeds& n) -> std::string {
       return n.curvature ? trackerRow(s.method.tracker).curvature : "";
     }},
    {StageId::kAdvectVelocity, "advect_velocity",
     [](StageId, const Scene& s, const SceneNeeds& n) -> std::string {
       return n.solve ? std::string(toString(s.method.advection)) + " advection of u_G" : "";
     }},
    {StageId::kViscosity, "viscosity",
     [](StageId, const Scene&, const SceneNeeds& n) -> std::string {
       return n.viscous ? "a phase has viscosity > 0 (implicit)" : "";
     }},
    {StageId::kProjection, "projection",
     [](StageId, const Scene&, const SceneNeeds& n) -> std::string {
       return n.solve ? n.drivers : "";
     }},
};

}  // namespace

const char* stageName(StageId id) {
  for (const StageRow& row : kStages)
    if (row.id == id) return row.name;
  throw std::logic_error("a stage without its row in kStages");
}

std::vector<PlannedStage> planStages(const Scene& scene) {
  const SceneNeeds needs = sceneNeeds(scene);
  std::vector<PlannedStage> plan;
  for (const StageRow& row : kStages) {
    std::string reason = row.needs(row.id, scene, needs);
    if (!reason.empty()) plan.push_back({row.id, row.name, std::move(reason)});
  }
  return plan;
}

bool plansStage(const Scene& scene, StageId id) {
  const std::vector<PlannedStage> plan = planStages(scene);
  return std::any_of(plan.begin(), plan.end(), [id](const PlannedStage& s) { return s.id == id; });
}

}  // namespace bubblesim
