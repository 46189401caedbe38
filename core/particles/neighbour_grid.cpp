#include "core/particles/neighbour_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace bubblesim {

template <int D>
NeighbourGrid<D>::NeighbourGrid(const Grid<D>& grid, const std::vector<Vec<D>>& positions)
    : positions_(&positions), dx_(grid.dx()) {
  if (positions.empty()) return;
  // Bins are the grid's cells: the box spans the cells the particles lie in.
  Index<D> lo = Index<D>::Constant(std::numeric_limits<int>::max());
  Index<D> hi = Index<D>::Constant(std::numeric_limits<int>::min());
  std::vector<Index<D>> cells(positions.size());
  for (std::size_t p = 0; p < positions.size(); ++p) {
    Index<D> c;
    for (int a = 0; a < D; ++a)
      c[a] = static_cast<int>(std::floor((positions[p][a] - grid.origin()[a]) / dx_));
    cells[p] = c;
    lo = lo.cwiseMin(c);
    hi = hi.cwiseMax(c);
  }
  lo_cell_ = lo;
  origin_ = grid.origin() + lo.template cast<double>() * dx_;
  extent_ = hi - lo + Index<D>::Ones();
  std::size_t bins = 1;
  for (int a = 0; a < D; ++a) bins *= static_cast<std::size_t>(extent_[a]);
  start_.assign(bins + 1, 0);
  std::vector<std::uint32_t> bin_of(positions.size());
  for (std::size_t p = 0; p < positions.size(); ++p) {
    bin_of[p] = static_cast<std::uint32_t>(linear(cells[p] - lo));
    ++start_[bin_of[p] + 1];
  }
  for (std::size_t b = 0; b < bins; ++b) start_[b + 1] += start_[b];
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  order_.resize(positions.size());
  for (std::size_t p = 0; p < positions.size(); ++p)
    order_[fill[bin_of[p]]++] = static_cast<std::uint32_t>(p);
  sorted_.resize(positions.size());
  for (std::size_t s = 0; s < order_.size(); ++s) sorted_[s] = positions[order_[s]];
}

template <int D>
std::int64_t NeighbourGrid<D>::closest(const Vec<D>& x, double r) const {
  std::int64_t best = -1;
  double best_d2 = std::numeric_limits<double>::infinity();
  forEachWithin(x, r, [&](std::uint32_t p, double d2) {
    if (d2 < best_d2 || (d2 == best_d2 && p < best)) {
      best_d2 = d2;
      best = p;
    }
  });
  return best;
}

template <int D>
std::uint32_t NeighbourGrid<D>::countInCell(const Index<D>& c) const {
  if (positions_ == nullptr || positions_->empty()) return 0;
  const Index<D> b = c - lo_cell_;
  if ((b.array() < 0).any() || (b.array() >= extent_.array()).any()) return 0;
  const std::size_t bin = linear(b);
  return start_[bin + 1] - start_[bin];
}

template class NeighbourGrid<2>;
template class NeighbourGrid<3>;

}  // namespace bubblesim
