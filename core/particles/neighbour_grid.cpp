#include "core/particles/neighbour_grid.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace bubblesim {

namespace {

// In-place inclusive prefix sum, in blocks: each thread sums its block, the block totals are
// summed serially (one per thread), then each block adds its offset.
void prefixSum(std::vector<std::uint32_t>& v) {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(v.size());
  std::vector<std::uint32_t> block_total;
#pragma omp parallel
  {
    const int threads = omp_get_num_threads(), me = omp_get_thread_num();
#pragma omp single
    block_total.assign(static_cast<std::size_t>(threads) + 1, 0);
    const std::ptrdiff_t lo = n * me / threads, hi = n * (me + 1) / threads;
    std::uint32_t sum = 0;
    for (std::ptrdiff_t k = lo; k < hi; ++k) v[k] = sum += v[k];
    block_total[static_cast<std::size_t>(me) + 1] = sum;
#pragma omp barrier
#pragma omp single
    for (int t = 0; t < threads; ++t) block_total[t + 1] += block_total[t];
    const std::uint32_t offset = block_total[static_cast<std::size_t>(me)];
    for (std::ptrdiff_t k = lo; k < hi; ++k) v[k] += offset;
  }
}

}  // namespace

// A counting sort in parallel: the particles' bins, the bins' counts (atomic), their prefix sum,
// the slots filled in any order, then each bin's slots sorted by particle index, so the order is
// that of a serial counting sort for any thread count.
template <int D>
NeighbourGrid<D>::NeighbourGrid(const Grid<D>& grid, const std::vector<Vec<D>>& positions)
    : positions_(&positions), dx_(grid.dx()) {
  if (positions.empty()) return;
  const std::ptrdiff_t count = static_cast<std::ptrdiff_t>(positions.size());
  // Bins are the grid's cells: the box spans the cells the particles lie in.
  Index<D> lo = Index<D>::Constant(std::numeric_limits<int>::max());
  Index<D> hi = Index<D>::Constant(std::numeric_limits<int>::min());
  std::vector<Index<D>> cells(positions.size());
#pragma omp parallel
  {
    Index<D> my_lo = lo, my_hi = hi;
#pragma omp for schedule(static)
    for (std::ptrdiff_t p = 0; p < count; ++p) {
      Index<D> c;
      for (int a = 0; a < D; ++a)
        c[a] = static_cast<int>(std::floor((positions[p][a] - grid.origin()[a]) / dx_));
      cells[p] = c;
      my_lo = my_lo.cwiseMin(c);
      my_hi = my_hi.cwiseMax(c);
    }
#pragma omp critical(neighbour_grid_box)
    {
      lo = lo.cwiseMin(my_lo);
      hi = hi.cwiseMax(my_hi);
    }
  }
  lo_cell_ = lo;
  origin_ = grid.origin() + lo.template cast<double>() * dx_;
  extent_ = hi - lo + Index<D>::Ones();
  std::size_t bins = 1;
  for (int a = 0; a < D; ++a) bins *= static_cast<std::size_t>(extent_[a]);
  start_.assign(bins + 1, 0);
  std::vector<std::uint32_t> bin_of(positions.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t p = 0; p < count; ++p) {
    bin_of[p] = static_cast<std::uint32_t>(linear(cells[p] - lo));
#pragma omp atomic
    ++start_[bin_of[p] + 1];
  }
  prefixSum(start_);
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  order_.resize(positions.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t p = 0; p < count; ++p) {
    std::uint32_t slot;
#pragma omp atomic capture
    slot = fill[bin_of[p]]++;
    order_[slot] = static_cast<std::uint32_t>(p);
  }
#pragma omp parallel for schedule(dynamic, 4096)
  for (std::ptrdiff_t b = 0; b < static_cast<std::ptrdiff_t>(bins); ++b)
    if (start_[b + 1] - start_[b] > 1)
      std::sort(order_.begin() + start_[b], order_.begin() + start_[b + 1]);
  sorted_.resize(positions.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t s = 0; s < count; ++s) sorted_[s] = positions[order_[s]];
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
