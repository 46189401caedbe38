#include "cpu/topology/free_surface.h"

namespace bubblesim::cpu {

template <int D>
std::vector<char> underTheFreeSurface(const InterfaceState<D>& interfaces) {
  const RegionTable& table = interfaces.table;
  const Grid<D>& grid = interfaces.chi.grid();
  std::vector<char> under(static_cast<std::size_t>(table.size()), 0);
  if (table[0].kind != PhaseKind::kGas) return under;
  const auto regionAt = [&](Index<D> c) { return grid.containsCell(c) ? interfaces.chi(c) : -1; };
  for (std::size_t n = 0; n < grid.cellCount(); ++n) {
    const int r = interfaces.chi[n];
    if (r == 0 || table[r].kind != PhaseKind::kGas || under[static_cast<std::size_t>(r)]) continue;
    const Index<D> c = grid.cellFromLinear(n);
    for (int a = 0; a < D; ++a)
      for (int step : {-1, 1}) {
        Index<D> next = c;
        next[a] += step;
        const int first = regionAt(next);
        if (first < 0) continue;
        next[a] += step;
        const bool film = table[first].kind == PhaseKind::kLiquid && regionAt(next) == 0;
        if (first == 0 || film) under[static_cast<std::size_t>(r)] = 1;
      }
  }
  return under;
}

template std::vector<char> underTheFreeSurface<2>(const InterfaceState<2>&);
template std::vector<char> underTheFreeSurface<3>(const InterfaceState<3>&);

}  // namespace bubblesim::cpu
