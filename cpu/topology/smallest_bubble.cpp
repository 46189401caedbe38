#include "cpu/topology/smallest_bubble.h"

#include <vector>

#include "cpu/topology/region_components.h"

namespace bubblesim::cpu {

namespace {

bool isBubble(const RegionTable& table, int id) {
  return id > 0 && table[id].active() && table[id].kind == PhaseKind::kGas;
}

// The active bubble of least volume, or -1.
template <int D>
int smallestBubble(const InterfaceState<D>& interfaces) {
  const RegionTable& table = interfaces.table;
  const Grid<D>& grid = interfaces.chi.grid();
  int smallest = -1;
  double least = 0.0;
  for (int id = 1; id < table.size(); ++id) {
    if (!isBubble(table, id)) continue;
    const double volume = enclosedVolume(interfaces.phi[static_cast<std::size_t>(id)], grid);
    if (smallest < 0 || volume < least) {
      smallest = id;
      least = volume;
    }
  }
  return smallest;
}

}  // namespace

template <int D>
std::pair<int, int> smallestBubbleAndNeighbour(const InterfaceState<D>& interfaces) {
  const RegionTable& table = interfaces.table;
  const Grid<D>& grid = interfaces.chi.grid();
  const int smallest = smallestBubble(interfaces);
  if (smallest < 0) return {-1, -1};
  std::vector<std::size_t> contacts(static_cast<std::size_t>(table.size()), 0);
  for (std::size_t n = 0; n < grid.cellCount(); ++n) {
    if (interfaces.chi[n] != smallest) continue;
    forEachFaceAndBeyond(interfaces.chi, grid.cellFromLinear(n), [&](int first, int second) {
      if (first == smallest || first < 0) return;
      const int other = isBubble(table, first) ? first : second;  // or across a one-cell film
      if (other != smallest && other >= 0 && isBubble(table, other))
        ++contacts[static_cast<std::size_t>(other)];
    });
  }
  int neighbour = -1;
  for (int id = 1; id < table.size(); ++id)
    if (contacts[static_cast<std::size_t>(id)] >
        (neighbour < 0 ? 0 : contacts[static_cast<std::size_t>(neighbour)]))
      neighbour = id;
  if (neighbour < 0) return {-1, -1};
  return {smallest, neighbour};
}

template std::pair<int, int> smallestBubbleAndNeighbour<2>(const InterfaceState<2>&);
template std::pair<int, int> smallestBubbleAndNeighbour<3>(const InterfaceState<3>&);

}  // namespace bubblesim::cpu
