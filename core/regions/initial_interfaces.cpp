#include "core/regions/initial_interfaces.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/regions/shape_sdf.h"
#include "core/scene/number_text.h"
#include "core/scene/scene_error.h"

namespace bubblesim {
namespace {

template <int D>
std::string formatPoint(const Vec<D>& x) {
  std::ostringstream s;
  s << "(";
  for (int a = 0; a < D; ++a) s << (a ? ", " : "") << x[a];
  s << ")";
  return s.str();
}

}  // namespace

template <int D>
void regionCellBox(const Grid<D>& grid, const Shape& shape, double band, Index<D>& lo,
                   Index<D>& hi) {
  const Box<D> box = boundingBox<D>(shape);
  for (int a = 0; a < D; ++a) {
    const double l = (box.lo[a] - band - grid.origin()[a]) / grid.dx() - 0.5;
    const double h = (box.hi[a] + band - grid.origin()[a]) / grid.dx() - 0.5;
    lo[a] = std::isfinite(l) ? static_cast<int>(std::max(0.0, std::ceil(l))) : 0;
    hi[a] = std::isfinite(h)
                ? static_cast<int>(std::min<double>(grid.resolution()[a], std::floor(h) + 1.0))
                : grid.resolution()[a];
    if (std::isfinite(l) && l > grid.resolution()[a]) lo[a] = grid.resolution()[a];
    if (std::isfinite(h) && h < 0) hi[a] = 0;
  }
}

template <int D>
Grid<D> sceneGrid(const Scene& scene) {
  Vec<D> origin;
  Index<D> resolution;
  for (int a = 0; a < D; ++a) {
    origin[a] = scene.domain.origin[a];
    resolution[a] = scene.domain.resolution[a];
  }
  return Grid<D>(origin, scene.domain.dx, resolution);
}

template <int D>
double initialSignedDistance(const Scene& scene, int id, const Vec<D>& x) {
  if (id > 0) return signedDistance<D>(scene.region(id).shape, x);
  double nearest = std::numeric_limits<double>::infinity();
  for (int other = 1; other < scene.regionCount(); ++other)
    nearest = std::min(nearest, signedDistance<D>(scene.region(other).shape, x));
  return -nearest;
}

template <int D>
InterfaceState<D> buildInitialInterfaces(const Scene& scene, const Grid<D>& grid) {
  InterfaceState<D> state;
  state.table = RegionTable(scene);
  state.band = static_cast<float>((scene.method.band_cells + 0.5) * grid.dx());
  state.chi = Field<std::int32_t, D>(grid, 0);
  state.phi.resize(static_cast<std::size_t>(scene.regionCount()));
  // Ambient: minus the distance to the nearest other region, -band where none is near.
  state.phi[0] = RegionalLevelSet<D>(grid, Index<D>::Zero(), grid.resolution(), state.band);
  RegionalLevelSet<D>& ambient = state.phi[0];
  ambient.forEachCell([&](const Index<D>& c) { ambient.set(c, -state.band); });

  for (int id = 1; id < scene.regionCount(); ++id) {
    const RegionSpec& spec = scene.region(id);
    const std::string where = "/regions/" + std::to_string(id - 1);
    Index<D> lo, hi;
    regionCellBox<D>(grid, spec.shape, state.band, lo, hi);
    RegionalLevelSet<D> phi(grid, lo, hi, state.band);
    std::size_t inside = 0;
    phi.forEachCell([&](const Index<D>& c) {
      const double d = signedDistance<D>(spec.shape, grid.cellCenter(c));
      phi.set(c, static_cast<float>(d));
      ambient.set(c, std::max(ambient.value(c), static_cast<float>(-d)));
      if (d >= 0) return;
      ++inside;
      const std::int32_t other = state.chi(c);
      if (other != 0) {
        const std::string other_where = "/regions/" + std::to_string(other - 1);
        throw SceneError(where + "/shape",
                         "region \"" + spec.name + "\" overlaps region \"" +
                             scene.region(other).name + "\" (" + other_where + ") at " +
                             formatPoint<D>(grid.cellCenter(c)) +
                             "; regions must not overlap: carve one out of the other with a "
                             "\"difference\" shape or move them apart");
      }
      state.chi(c) = id;
    });
    if (inside == 0)
      throw SceneError(where + "/shape",
                       "region \"" + spec.name +
                           "\" covers no cell centre of the domain: it lies outside the domain "
                           "or is smaller than a cell (dx = " +
                           numberText(grid.dx()) +
                           "); move it inside or refine /domain/resolution");
    state.phi[static_cast<std::size_t>(id)] = std::move(phi);
  }

  state.phi_global = Field<float, D>(grid, 0.0f);
  for (std::size_t n = 0; n < grid.cellCount(); ++n) {
    const Index<D> c = grid.cellFromLinear(n);
    state.phi_global[n] =
        std::min(0.0f, state.phi[static_cast<std::size_t>(state.chi[n])].value(c));
  }
  for (int id = 0; id < state.table.size(); ++id)
    state.table[id].rest_volume = enclosedVolume(state.phi[static_cast<std::size_t>(id)], grid);
  return state;
}

template void regionCellBox<2>(const Grid<2>&, const Shape&, double, Index<2>&, Index<2>&);
template void regionCellBox<3>(const Grid<3>&, const Shape&, double, Index<3>&, Index<3>&);
template Grid<2> sceneGrid<2>(const Scene&);
template Grid<3> sceneGrid<3>(const Scene&);
template InterfaceState<2> buildInitialInterfaces<2>(const Scene&, const Grid<2>&);
template double initialSignedDistance<2>(const Scene&, int, const Vec<2>&);
template double initialSignedDistance<3>(const Scene&, int, const Vec<3>&);
template InterfaceState<3> buildInitialInterfaces<3>(const Scene&, const Grid<3>&);

}  // namespace bubblesim
