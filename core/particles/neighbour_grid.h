// \brief Radius queries over one particle set: particles binned by the simulation grid's cells
// (counting sort over the box of cells the particles occupy), so a query within r visits the
// bins the sphere of radius r around the point touches. Memory follows the particles' bounding
// box, plus one sorted copy of the positions.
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

  // Calls f(index, squared distance) for every particle within radius r of x, bin by bin in
  // linear order and in sorting order within a bin. Rows of bins along x are scanned as one
  // contiguous run of the sorted positions, clipped to the sphere's chord through the row.
  template <typename F>
  void forEachWithin(const Vec<D>& x, double r, F&& f) const {
    if (positions_ == nullptr || positions_->empty()) return;
    const Vec<D> local = (x - origin_) / dx_;  // x in bin units
    const double reach = r / dx_;
    Index<D> lo, hi;
    for (int a = 0; a < D; ++a) {
      lo[a] = std::max(0, static_cast<int>(std::floor(local[a] - reach - 1e-9)));
      hi[a] = std::min(extent_[a] - 1, static_cast<int>(std::floor(local[a] + reach + 1e-9)));
      if (lo[a] > hi[a]) return;
    }
    // Bins are chosen with a slack of 1e-9 bins, so that rounding in the bin coordinates never
    // drops a particle the exact test below keeps.
    const double r2 = r * r, reach2 = (reach + 1e-9) * (reach + 1e-9);
    Index<D> b = lo;  // b[0] unused: the row's x range comes from its chord
    while (true) {
      // Squared distance (bin units) from x to the row's slab in the outer axes.
      double outer2 = 0.0;
      for (int a = 1; a < D; ++a) {
        const double gap = std::max({0.0, b[a] - local[a], local[a] - (b[a] + 1)});
        outer2 += gap * gap;
      }
      if (outer2 <= reach2) {
        const double chord = std::sqrt(reach2 - outer2);
        Index<D> first = b, last = b;
        first[0] = std::max(lo[0], static_cast<int>(std::floor(local[0] - chord)));
        last[0] = std::min(hi[0], static_cast<int>(std::floor(local[0] + chord)));
        if (first[0] <= last[0]) {
          const std::uint32_t end = start_[linear(last) + 1];
          for (std::uint32_t s = start_[linear(first)]; s < end; ++s) {
            const double d2 = (sorted_[s] - x).squaredNorm();
            if (d2 <= r2) f(order_[s], d2);
          }
        }
      }
      int a = 1;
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
  std::vector<Vec<D>> sorted_;        // positions in order_'s order (contiguous per bin)
};

}  // namespace bubblesim
