#include "apps/bubblesim/scene_summary.h"

#include <cmath>
#include <iomanip>
#include <string>
#include <vector>

#include "core/regions/initial_interfaces.h"
#include "core/regions/shape_sdf.h"
#include "core/sim/memory_estimate.h"
#include "core/sim/stage_plan.h"
#include "core/sim/time_step_limits.h"

namespace bubblesim {
namespace {

void printVector(std::ostream& out, const Point& p, int d) {
  out << "(";
  for (int a = 0; a < d; ++a) out << (a ? ", " : "") << p[a];
  out << ")";
}

// "<label><dt> s<when>, >= N substep(s) per frame", with a warning past /time/max_substeps; nothing
// for an unlimited one.
void printSubstepLimit(std::ostream& out, const char* label, const TimeStepLimit& limit,
                       const char* when, const Scene& scene) {
  if (!std::isfinite(limit.dt)) return;
  const int substeps = static_cast<int>(std::ceil(1.0 / scene.time.fps / limit.dt - 1e-9));
  out << label << limit.dt << " s" << when << ", >= " << substeps << " substep(s) per frame";
  if (substeps > scene.time.max_substeps)
    out << "  WARNING: more than /time/max_substeps = " << scene.time.max_substeps;
  out << "\n";
}

template <int D>
FrameSizeEstimate printRegions(const Scene& scene, std::ostream& out) {
  const Grid<D> grid = sceneGrid<D>(scene);
  const InterfaceState<D> state = buildInitialInterfaces<D>(scene, grid);
  const char* unit = D == 2 ? "m^2" : "m^3";
  out << "regions:      " << state.table.size() << "\n";
  for (const RegionInfo& r : state.table.rows()) {
    out << "  [" << r.id << "] " << std::left << std::setw(16) << r.name << std::right << " "
        << std::setw(6) << toString(r.kind) << "  rho " << r.density << "  "
        << (r.id == 0 ? "ambient" : shapeTypeName(scene.region(r.id).shape)) << "  volume "
        << r.rest_volume << " " << unit << "\n";
  }
  out << "interfaces:   " << formatBytes(static_cast<double>(state.bytes()))
      << " (chi_G, phi_G, regional level sets)\n";
  // With the films between an emitter's bubbles.
  printSubstepLimit(out, "capillary dt: ",
                    capillaryLimit(regionsOfTheRun(scene), scene.surface_tension, grid.dx()), "",
                    scene);
  printSubstepLimit(out, "film dt:      ", filmStartLimit(scene), " at the start", scene);
  return estimateFrameSize(state, scene.output, scene.method.particles_per_cell, grid);
}

template <int D>
FrameSizeEstimate outputFrame(const Scene& scene) {
  const Grid<D> grid = sceneGrid<D>(scene);
  return estimateFrameSize(buildInitialInterfaces<D>(scene, grid), scene.output,
                           scene.method.particles_per_cell, grid);
}

}  // namespace

FrameSizeEstimate estimateOutputFrame(const Scene& scene) {
  return scene.dimension == 2 ? outputFrame<2>(scene) : outputFrame<3>(scene);
}

void printSceneSummary(const Scene& scene, std::ostream& out, double max_memory) {
  const int d = scene.dimension;
  const DomainSpec& dom = scene.domain;
  std::size_t cells = 1;
  for (int a = 0; a < d; ++a) cells *= static_cast<std::size_t>(dom.resolution[a]);
  out << "scene:        " << scene.name << " (hash " << scene.hash << ")\n";
  out << "dimension:    " << d << "\n";
  out << "domain:       origin ";
  printVector(out, dom.origin, d);
  out << ", size ";
  printVector(out, dom.size, d);
  out << "\ngrid:         ";
  for (int a = 0; a < d; ++a) out << (a ? " x " : "") << dom.resolution[a];
  out << " = " << cells << " cells, dx = " << dom.dx << "\n";
  out << "time:         " << scene.time.frames << " frames at " << scene.time.fps
      << " fps (t_end = " << scene.time.frames / scene.time.fps << " s), cfl " << scene.time.cfl
      << ", max " << scene.time.max_substeps << " substeps/frame\n";
  out << "gravity:      ";
  printVector(out, scene.gravity, d);
  out << "\nsurface tension: " << scene.surface_tension << " N/m\n";
  out << "phases:      ";
  for (const Phase& p : scene.phases)
    out << " " << p.name << " (" << toString(p.kind) << ", rho " << p.density << ", mu "
        << p.viscosity << ")";
  out << "\n";
  const FrameSizeEstimate frame =
      d == 2 ? printRegions<2>(scene, out) : printRegions<3>(scene, out);
  out << "boundary:    ";
  const char* axes = "xyz";
  for (int a = 0; a < d; ++a)
    for (int s = 0; s < 2; ++s)
      out << " " << axes[a] << (s ? "+" : "-") << "=" << toString(scene.boundary[a][s]);
  out << "\nmethod:       tracker " << toString(scene.method.tracker) << ", advection "
      << toString(scene.method.advection) << ", pressure tolerance "
      << scene.method.pressure_tolerance << ", narrow band " << scene.method.band_cells
      << " cells\n";
  // Regions of one liquid phase (a drop above its bath) merge where they come to touch, unless
  // the scene turns that rule off (docs/method.md §4 step 4).
  for (std::size_t p = 0; p < scene.phases.size() && !scene.method.topology.merge_liquids; ++p) {
    if (scene.phases[p].kind != PhaseKind::kLiquid) continue;
    std::vector<std::string> names;
    for (int id = 0; id <= static_cast<int>(scene.regions.size()); ++id)
      if (scene.region(id).phase == static_cast<int>(p)) names.push_back(scene.region(id).name);
    if (names.size() < 2) continue;
    out << "  NOTE: liquid \"" << scene.phases[p].name << "\" fills " << names.size()
        << " regions (";
    for (std::size_t k = 0; k < names.size(); ++k) out << (k ? ", " : "") << names[k];
    out << "): where they meet they keep their interface, since "
           "/method/topology/merge_liquids is false\n";
  }
  const auto plan = planStages(scene);
  out << "stages:       " << (plan.empty() ? "none needed (nothing moves)" : "") << "\n";
  for (const PlannedStage& s : plan)
    out << "  " << std::left << std::setw(20) << s.name << std::right << " (" << s.reason << ")\n";
  out << "memory:       about " << formatBytes(estimateHostBytes(scene)) << " host (available "
      << formatBytes(static_cast<double>(availableHostBytes()))
      << (max_memory > 0 ? ", --max-memory " + formatBytes(max_memory) : std::string()) << ")\n";
  out << "output:       grids";
  if (scene.output.surface) out << " surface";
  if (scene.output.regions) out << " one-per-region";
  if (scene.output.velocity) out << " vel";
  out << ", files " << scene.output.prefix << ".NNNN.vdb";
  if (scene.output.particles) out << " and " << scene.output.prefix << "_particles.NNNN.vdb";
  if (scene.output.region_ids) out << " and " << scene.output.prefix << "_regions.NNNN.vdb";
  if (scene.interfacial_flow) out << " and " << scene.output.prefix << "_film.NNNN.vdb";
  out << "\n";
  out << "output size:  about " << std::llround(frame.bytes) << " bytes per frame ("
      << formatBytes(frame.bytes) << "; " << frame.voxels << " voxels"
      << (scene.output.particles ? " and " + std::to_string(frame.points) + " particles" : "")
      << " in " << frame.leaves << " leaves of " << frame.grids << " grid(s), before compression), "
      << std::llround(frame.bytes * scene.time.frames) << " bytes for " << scene.time.frames
      << " frames\n";
}

}  // namespace bubblesim
