#include "cpu/topology/free_surface.h"

#include "cpu/topology/region_components.h"

namespace bubblesim::cpu {

template <int D>
std::vector<char> underTheFreeSurface(const InterfaceState<D>& interfaces) {
  const RegionTable& table = interfaces.table;
  const Grid<D>& grid = interfaces.chi.grid();
  std::vector<char> under(static_cast<std::size_t>(table.size()), 0);
  if (table[0].kind != PhaseKind::kGas) return under;
  for (std::size_t n = 0; n < grid.cellCount(); ++n) {
    const int r = interfaces.chi[n];
    if (r == 0 || table[r].kind != PhaseKind::kGas || under[static_cast<std::size_t>(r)]) continue;
    forEachFaceAndBeyond(interfaces.chi, grid.cellFromLinear(n), [&](int first, int second) {
      if (first < 0) return;
      const bool film = table[first].kind == PhaseKind::kLiquid && second == 0;
      if (first == 0 || film) under[static_cast<std::size_t>(r)] = 1;
    });
  }
  return under;
}

template std::vector<char> underTheFreeSurface<2>(const InterfaceState<2>&);
template std::vector<char> underTheFreeSurface<3>(const InterfaceState<3>&);

}  // namespace bubblesim::cpu
