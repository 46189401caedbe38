#include "core/sim/memory_estimate.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "core/regions/initial_interfaces.h"
#include "core/scene/scene_error.h"
#include "core/sim/sim_state.h"
#include "core/sim/stage_plan.h"

namespace bubblesim {
namespace {

// In double: a mistyped resolution must give a huge estimate, not an overflowed small one.
template <int D>
double estimate(const Scene& scene) {
  const Grid<D> grid = sceneGrid<D>(scene);
  const double band = (scene.method.band_cells + 0.5) * grid.dx();
  double cells = 1.0, faces = 0.0;
  for (int a = 0; a < D; ++a) cells *= grid.resolution()[a];
  for (int a = 0; a < D; ++a) faces += cells / grid.resolution()[a] * (grid.resolution()[a] + 1);
  // chi_G, phi_G, the ambient level set, the merged surface for output; u_G faces.
  double bytes = cells * (4 + 4 + 4 + 4) + faces * 4;
  // The stages' working memory, per cell (measured from their buffers): MGPCG (double p, five
  // float vectors, face weights and jumps, the coarse levels), the advection scratch copy and
  // the interface curvature, the face densities of the substep (SimState, double per face); the
  // implicit viscosity's CG vectors for one component.
  if (plansStage(scene, StageId::kProjection))
    bytes += cells * (8 + 5 * 4 + 8 * D + 4) * 8.0 / 7.0 + 2 * faces * 4 + faces * 8;
  if (plansStage(scene, StageId::kViscosity)) bytes += cells * (8.0 * 6 + 4.0 * D);
  for (const RegionSpec& r : scene.regions) {
    Index<D> lo, hi;
    regionCellBox<D>(grid, r.shape, band, lo, hi);
    double n = 1.0;
    for (int a = 0; a < D; ++a) n *= std::max(0, hi[a] - lo[a]);
    bytes += n * 4;
    // MLSLS particles (mlsls tracker): n_seed per boundary cell, bounded by the surface of the
    // shape's box (the region's box less its band; a sphere has half of it), once for the
    // region and once for the region across (the ambient samples every boundary too). The
    // default scene: 49k estimated, 19-23k in the run. Per particle its position and normal, the
    // substep's scratch (fitted normals and curvatures, neighbour bins with their sorted copy of
    // the positions, densities, flags) and one MLS fit with its
    // neighbours' hull (about 200 B in 2D, 500 B in 3D: frame, coefficients, ~10-20 hull points)
    // and the fit particle-to-grid hands to grid-to-particle (OwnFit); per box cell
    // particle-to-grid's status, closest particle and flood-fill marks.
    if (scene.method.tracker == TrackerKind::kMlsls) {
      const int margin = 2 * static_cast<int>(std::ceil(band / grid.dx()));
      double shape = 1.0;
      for (int a = 0; a < D; ++a) shape *= std::max(1, hi[a] - lo[a] - margin);
      double surface = 0.0;
      for (int a = 0; a < D; ++a) surface += 2.0 * shape / std::max(1, hi[a] - lo[a] - margin);
      const double particles = 2.0 * surface * scene.method.particles_per_cell;
      const double per_particle = 4.0 * D * 8 + 24 + (D == 2 ? 200 : 500) + sizeof(OwnFit<D>);
      bytes += particles * per_particle + n * 6;
    }
  }
  return bytes;
}

}  // namespace

double estimateHostBytes(const Scene& scene) {
  return scene.dimension == 2 ? estimate<2>(scene) : estimate<3>(scene);
}

std::size_t availableHostBytes() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  std::size_t value = 0;
  std::string unit;
  while (in >> key >> value >> unit)
    if (key == "MemAvailable:") return value * 1024;
  return 0;
}

// Two decimals in the largest fitting unit; three significant digits past the largest unit.
std::string formatBytes(double bytes) {
  const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  int u = 0;
  while (bytes >= 1024.0 && u < 6) {
    bytes /= 1024.0;
    ++u;
  }
  char text[48];
  const bool beyond_units = u == 6 && bytes >= 1000;  // 1.83e+05 EiB, not 18 digits
  std::snprintf(text, sizeof text,
                u == 0         ? "%.0f %s"
                : beyond_units ? "%.3g %s"
                               : "%.2f %s",
                bytes, units[u]);
  return text;
}

void requireHostMemory(const Scene& scene, double max_bytes) {
  const double need = estimateHostBytes(scene);
  const double have = static_cast<double>(availableHostBytes());
  if (max_bytes > 0 && need > max_bytes && (have <= 0 || max_bytes <= have))
    throw SceneError("/domain/resolution", "the scene needs about " + formatBytes(need) +
                                               " of host memory but --max-memory caps it at " +
                                               formatBytes(max_bytes) +
                                               "; lower the resolution or raise --max-memory");
  if (have > 0 && need > have)
    throw SceneError("/domain/resolution",
                     "the scene needs about " + formatBytes(need) + " of host memory but " +
                         formatBytes(have) +
                         " are available; lower the resolution or run on a larger machine");
}

double parseByteSize(const std::string& text) {
  std::size_t used = 0;
  double value = -1.0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    return -1.0;
  }
  if (!(value >= 0) || !std::isfinite(value) || !std::isdigit(static_cast<unsigned char>(text[0])))
    return -1.0;
  std::string unit = text.substr(used);
  for (char& c : unit) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  const std::string prefixes = "KMGT";
  double scale = 1.0;
  if (!unit.empty() && unit != "B") {
    const auto p = prefixes.find(unit[0]);
    const std::string rest = unit.substr(1);
    if (p == std::string::npos || !(rest.empty() || rest == "B" || rest == "IB")) return -1.0;
    for (std::size_t i = 0; i <= p; ++i) scale *= 1024.0;
  }
  return value * scale;
}

}  // namespace bubblesim
