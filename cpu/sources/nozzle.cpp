#include "cpu/sources/nozzle.h"

#include <algorithm>
#include <cmath>

#include "core/grid/math_constants.h"

namespace bubblesim::cpu {

template <int D>
double Nozzle<D>::distance(const Vec<D>& x) const {
  const double across = radial(x) - wall_radius, along = height(x) - depth;
  if (across > 0 && along > 0) return std::hypot(across, along);
  return std::max(across, along);
}

template <int D>
void Nozzle<D>::cellBox(const Grid<D>& grid, double margin, Index<D>& lo, Index<D>& hi) const {
  const double reach = std::max(radius, wall_radius) + margin;
  Vec<D> a = centre - Vec<D>::Constant(reach), b = centre + Vec<D>::Constant(reach);
  a[axis] = b[axis] = centre[axis];
  (side == 0 ? b : a)[axis] += inward() * (depth + margin);
  lo = grid.cellContaining(a).cwiseMax(Index<D>::Zero());
  hi = (grid.cellContaining(b) + Index<D>::Ones()).cwiseMin(grid.resolution());
}

template <int D>
double Nozzle<D>::patchArea(const Grid<D>& grid) const {
  Index<D> lo, hi;
  cellBox(grid, 0.0, lo, hi);
  const int layer = side == 0 ? 0 : grid.resolution()[axis] - 1;  // the cells on the wall
  lo[axis] = layer;
  hi[axis] = layer + 1;
  int cells = 0;
  forEachIndexInBox<D>(lo, hi - Index<D>::Ones(),
                       [&](const Index<D>& c) { cells += holdsCell(grid.cellCenter(c)); });
  return cells * std::pow(grid.dx(), D - 1);
}

template <int D>
Nozzle<D> nozzleOf(const SourceSpec& source, const Grid<D>& grid) {
  Nozzle<D> n;
  n.axis = source.axis;
  n.side = source.side;
  for (int a = 0; a < D; ++a) n.centre[a] = source.centre[static_cast<std::size_t>(a)];
  n.radius = source.radius;
  n.depth = kNozzleDepthCells * grid.dx();
  n.speed = source.speed;
  const double area = n.patchArea(grid);
  n.wall_radius = D == 2 ? area / 2 : std::sqrt(area / kPi);
  return n;
}

template struct Nozzle<2>;
template struct Nozzle<3>;
template Nozzle<2> nozzleOf<2>(const SourceSpec&, const Grid<2>&);
template Nozzle<3> nozzleOf<3>(const SourceSpec&, const Grid<3>&);

}  // namespace bubblesim::cpu
