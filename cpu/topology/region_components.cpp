#include "cpu/topology/region_components.h"

#include <algorithm>

namespace bubblesim::cpu {

std::vector<std::int32_t> RegionComponents::piecesOf(std::int32_t id) const {
  std::vector<std::int32_t> pieces;
  for (std::size_t k = 0; k < region.size(); ++k)
    if (region[k] == id) pieces.push_back(static_cast<std::int32_t>(k));
  std::stable_sort(pieces.begin(), pieces.end(), [this](std::int32_t a, std::int32_t b) {
    return cells[static_cast<std::size_t>(a)] > cells[static_cast<std::size_t>(b)];
  });
  return pieces;
}

template <int D>
RegionComponents labelRegionComponents(const Field<std::int32_t, D>& chi) {
  const Grid<D>& grid = chi.grid();
  RegionComponents out;
  out.label.assign(grid.cellCount(), -1);
  std::vector<std::size_t> queue;
  for (std::size_t seed = 0; seed < grid.cellCount(); ++seed) {
    if (chi[seed] == 0 || out.label[seed] >= 0) continue;
    const std::int32_t piece = static_cast<std::int32_t>(out.region.size());
    const std::int32_t id = chi[seed];
    out.region.push_back(id);
    out.label[seed] = piece;
    queue.assign(1, seed);
    for (std::size_t head = 0; head < queue.size(); ++head)
      forEachFaceNeighbour<D>(grid, grid.cellFromLinear(queue[head]), [&](std::size_t n) {
        if (chi[n] != id || out.label[n] >= 0) return;
        out.label[n] = piece;
        queue.push_back(n);
      });
    out.cells.push_back(queue.size());
  }
  return out;
}

template RegionComponents labelRegionComponents<2>(const Field<std::int32_t, 2>&);
template RegionComponents labelRegionComponents<3>(const Field<std::int32_t, 3>&);

}  // namespace bubblesim::cpu
