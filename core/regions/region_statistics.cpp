#include "core/regions/region_statistics.h"

#include <algorithm>
#include <cmath>

namespace bubblesim {
namespace {

// Length of {φ = 0} over the cell-centre lattice of a 2D box, by marching squares with linear
// interpolation on the edges between neighbouring centres.
double perimeter2D(const RegionalLevelSet<2>& phi, const Grid<2>& grid) {
  double length = 0.0;
  const Index<2> lo = phi.lo(), hi = phi.hi();
  for (int j = lo[1]; j + 1 < hi[1]; ++j)
    for (int i = lo[0]; i + 1 < hi[0]; ++i) {
      const double v[4] = {phi.value(Index<2>(i, j)), phi.value(Index<2>(i + 1, j)),
                           phi.value(Index<2>(i + 1, j + 1)), phi.value(Index<2>(i, j + 1))};
      const double corner[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
      double points[4][2];
      int count = 0;
      for (int e = 0; e < 4; ++e) {
        const double a = v[e], b = v[(e + 1) % 4];
        if ((a < 0) == (b < 0)) continue;
        const double t = a / (a - b);
        for (int k = 0; k < 2; ++k)
          points[count][k] = corner[e][k] + t * (corner[(e + 1) % 4][k] - corner[e][k]);
        ++count;
      }
      auto segment = [&](int p, int q) {
        return std::hypot(points[p][0] - points[q][0], points[p][1] - points[q][1]);
      };
      if (count == 2) length += segment(0, 1);
      if (count == 4) length += segment(0, 1) + segment(2, 3);  // saddle: either pairing
    }
  return length * grid.dx();
}

}  // namespace

template <int D>
std::vector<RegionStatistics<D>> regionStatistics(const InterfaceState<D>& interfaces,
                                                  const MacField<D>& velocity) {
  const Grid<D>& grid = interfaces.chi.grid();
  const double dx = grid.dx(), cell = std::pow(dx, D);
  const bool has_velocity = velocity.grid().cellCount() == grid.cellCount();
  std::vector<RegionStatistics<D>> rows(interfaces.phi.size());
  for (std::size_t id = 0; id < rows.size(); ++id) {
    const RegionalLevelSet<D>& phi = interfaces.phi[id];
    double weight = 0.0;
    Vec<D> moment = Vec<D>::Zero(), momentum = Vec<D>::Zero();
    phi.forEachCell([&](const Index<D>& c) {
      const double h = heavisideRamp(phi.value(c), dx);
      if (h == 0.0) return;
      weight += h;
      moment += h * grid.cellCenter(c);
      if (has_velocity) momentum += h * velocity.cellCentred(c);
    });
    RegionStatistics<D>& r = rows[id];
    r.volume = weight * cell;
    if (weight > 0) {
      r.centroid = moment / weight;
      r.mean_velocity = momentum / weight;
    }
    if constexpr (D == 2) r.perimeter = perimeter2D(phi, grid);
  }
  return rows;
}

template std::vector<RegionStatistics<2>> regionStatistics<2>(const InterfaceState<2>&,
                                                              const MacField<2>&);
template std::vector<RegionStatistics<3>> regionStatistics<3>(const InterfaceState<3>&,
                                                              const MacField<3>&);

}  // namespace bubblesim
