// \brief Radius queries over one particle set: particles binned by the simulation grid's cells
// (counting sort over the box of cells the particles occupy), so a query within r visits the
// (2⌈r/dx⌉+1)^D bins around the point. Memory follows the particles' bounding box.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/grid/grid.h"
#include "core/particles/particle_set.h"

namespace bubblesim {

template <int D>
class NeighbourGrid {
 public:
  NeighbourGrid() = default;
  NeighbourGrid(const Grid<D>& grid, const std::vector<Vec<D>>& positions);

  // Calls f(index, squared distance) for every particle within radius r of x (unordered).
  template <typename F>
  void forEachWithin(const Vec<D>& x, double r, F&& f) const {
    if (positions_ == nullptr || positions_->empty()) return;
    const int reach = static_cast<int>(std::ceil(r / dx_));
    const Index<D> centre = binOf(x);
    Index<D> lo, hi;
    for (int a = 0; a < D; ++a) {
      lo[a] = std::max(0, centre[a] - reach);
      hi[a] = std::min(extent_[a] - 1, centre[a] + reach);
      if (lo[a] > hi[a]) return;
    }
    const double r2 = r * r;
    Index<D> b = lo;
    while (true) {
      const std::size_t bin = linear(b);
      for (std::uint32_t s = start_[bin]; s < start_[bin + 1]; ++s) {
        const std::uint32_t p = order_[s];
        const double d2 = ((*positions_)[p] - x).squaredNorm();
        if (d2 <= r2) f(p, d2);
      }
      int a = 0;
      for (; a < D; ++a) {
        if (++b[a] <= hi[a]) break;
        b[a] = lo[a];
      }
      if (a == D) break;
    }
  }

  // The particle closest to x within r, or -1.
  std::int64_t closest(const Vec<D>& x, double r) const;
  // Particles in the simulation-grid cell c.
  std::uint32_t countInCell(const Index<D>& c) const;

 private:
  // Bin of x relative to the box; may lie outside [0, extent) (then queries clip).
  Index<D> binOf(const Vec<D>& x) const {
    Index<D> b;
    for (int a = 0; a < D; ++a) b[a] = static_cast<int>(std::floor((x[a] - origin_[a]) / dx_));
    return b;
  }
  std::size_t linear(const Index<D>& b) const {
    std::size_t n = static_cast<std::size_t>(b[D - 1]);
    for (int a = D - 2; a >= 0; --a) n = n * static_cast<std::size_t>(extent_[a]) + b[a];
    return n;
  }

  const std::vector<Vec<D>>* positions_ = nullptr;
  Index<D> lo_cell_ = Index<D>::Zero();  // grid cell of bin 0
  Vec<D> origin_ = Vec<D>::Zero();       // world position of the box's low corner
  double dx_ = 1.0;
  Index<D> extent_ = Index<D>::Zero();
  std::vector<std::uint32_t> start_;  // bin -> first slot in order_; size bins + 1
  std::vector<std::uint32_t> order_;  // particle indices sorted by bin
};

}  // namespace bubblesim
