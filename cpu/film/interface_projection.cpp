#include "cpu/film/interface_projection.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "cpu/tracking/level_set_sampling.h"

namespace bubblesim::cpu {

template <int D>
ClosestInterface<D> closestInterface(const InterfaceState<D>& interfaces, const Grid<D>& grid,
                                     const Vec<D>& x) {
  const Index<D> c = grid.cellContaining(x);
  const Index<D> top = grid.resolution() - Index<D>::Ones();
  // The regions of the 3^D cells around x (at most 3^D of them).
  int regions[27];
  int count = 0;
  Index<D> k = Index<D>::Constant(-1);
  while (true) {
    const Index<D> cell = (c + k).cwiseMax(Index<D>::Zero()).cwiseMin(top);
    const int r = interfaces.chi(cell);
    if (std::find(regions, regions + count, r) == regions + count) regions[count++] = r;
    int a = 0;
    for (; a < D; ++a) {
      if (++k[a] <= 1) break;
      k[a] = -1;
    }
    if (a == D) break;
  }
  ClosestInterface<D> out;
  if (count < 2) return out;
  double best = std::numeric_limits<double>::infinity(), second = best;
  Vec<D> best_gradient = Vec<D>::Zero(), second_gradient = Vec<D>::Zero();
  for (int n = 0; n < count; ++n) {
    Vec<D> gradient;
    const double phi =
        sampleLevelSet(interfaces.phi[static_cast<std::size_t>(regions[n])], grid, x, gradient);
    if (phi < best) {
      second = best, second_gradient = best_gradient, out.b = out.a;
      best = phi, best_gradient = gradient, out.a = regions[n];
    } else if (phi < second) {
      second = phi, second_gradient = gradient, out.b = regions[n];
    }
  }
  out.found = true;
  out.psi = 0.5 * (best - second);
  out.gradient = 0.5 * (best_gradient - second_gradient);
  return out;
}

template <int D>
bool projectOntoInterface(const InterfaceState<D>& interfaces, const Grid<D>& grid, Vec<D>& x,
                          Vec<D>& normal) {
  Vec<D> y = x;
  for (int iteration = 0; iteration < 4; ++iteration) {
    const ClosestInterface<D> near = closestInterface(interfaces, grid, y);
    const double g2 = near.gradient.squaredNorm();
    if (!near.found || !(g2 > 1e-12)) return false;
    const Vec<D> step = near.psi / g2 * near.gradient;
    y -= step;
    if (step.norm() < 1e-3 * grid.dx()) break;
  }
  const ClosestInterface<D> at = closestInterface(interfaces, grid, y);
  if (!at.found || !(std::abs(at.psi) < 1e-2 * grid.dx())) return false;
  x = y;
  normal = at.gradient.normalized();
  return true;
}

template ClosestInterface<2> closestInterface<2>(const InterfaceState<2>&, const Grid<2>&,
                                                 const Vec<2>&);
template ClosestInterface<3> closestInterface<3>(const InterfaceState<3>&, const Grid<3>&,
                                                 const Vec<3>&);
template bool projectOntoInterface<2>(const InterfaceState<2>&, const Grid<2>&, Vec<2>&, Vec<2>&);
template bool projectOntoInterface<3>(const InterfaceState<3>&, const Grid<3>&, Vec<3>&, Vec<3>&);

}  // namespace bubblesim::cpu
