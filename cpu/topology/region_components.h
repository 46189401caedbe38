// \brief The connected pieces of each region (docs/method.md §4 step 4): face-connected sets of
// cells with the same χ_G, the ambient region excluded (it is everything else and never splits).
#pragma once

#include <cstdint>
#include <vector>

#include "core/grid/field.h"

namespace bubblesim::cpu {

struct RegionComponents {
  std::vector<std::int32_t> label;   // per cell: its piece, -1 in the ambient region
  std::vector<std::int32_t> region;  // per piece: its region id
  std::vector<std::size_t> cells;    // per piece: its cell count
  // The pieces of region `id`, largest first (ties: the lower label).
  std::vector<std::int32_t> piecesOf(std::int32_t id) const;
};

// One breadth-first pass over the grid (cells of χ_G = 0 skipped).
template <int D>
RegionComponents labelRegionComponents(const Field<std::int32_t, D>& chi);

// Calls f(neighbour's linear index) for each face neighbour of cell c inside the grid.
template <int D, typename F>
void forEachFaceNeighbour(const Grid<D>& grid, const Index<D>& c, F&& f) {
  for (int a = 0; a < D; ++a)
    for (int step : {-1, 1}) {
      Index<D> n = c;
      n[a] += step;
      if (n[a] >= 0 && n[a] < grid.resolution()[a]) f(grid.cellLinear(n));
    }
}

// Calls f(first, second) for each of the 2D axis directions from cell c: the χ_G of the face
// neighbour and of the cell beyond it, -1 outside the grid (a one-cell film between c and a
// region is first = the film, second = the region).
template <int D, typename F>
void forEachFaceAndBeyond(const Field<std::int32_t, D>& chi, const Index<D>& c, F&& f) {
  const Grid<D>& grid = chi.grid();
  const auto regionAt = [&](const Index<D>& n) { return grid.containsCell(n) ? chi(n) : -1; };
  for (int a = 0; a < D; ++a)
    for (int step : {-1, 1}) {
      Index<D> n = c;
      n[a] += step;
      const int first = regionAt(n);
      n[a] += step;
      f(first, first < 0 ? -1 : regionAt(n));
    }
}

}  // namespace bubblesim::cpu
