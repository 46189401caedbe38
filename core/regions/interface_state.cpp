#include "core/regions/interface_state.h"

#include <algorithm>
#include <cmath>

namespace bubblesim {

template <int D>
std::size_t InterfaceState<D>::bytes() const {
  std::size_t n = chi.size() * sizeof(std::int32_t) + phi_global.size() * sizeof(float);
  for (const auto& p : phi) n += p.bytes();
  return n;
}

template <int D>
double enclosedVolume(const RegionalLevelSet<D>& phi, const Grid<D>& grid) {
  const double dx = grid.dx();
  double cells = 0.0;
  phi.forEachCell([&](const Index<D>& c) { cells += heavisideRamp(phi.value(c), dx); });
  return cells * std::pow(dx, D);
}

template <int D>
double restVolumeShift(const RegionalLevelSet<D>& phi, const Grid<D>& grid, double rest_volume) {
  if (!(rest_volume > 0.0)) return 0.0;
  const double dx = grid.dx();
  double weight = 0.0, ramp_cells = 0.0;
  phi.forEachCell([&](const Index<D>& c) {
    const double h = heavisideRamp(phi.value(c), dx);
    weight += h;
    if (h > 0.0 && h < 1.0) ramp_cells += 1.0;
  });
  if (ramp_cells == 0.0) return 0.0;
  const double cell = std::pow(dx, D);
  const double area = ramp_cells * cell / dx;  // dV/dφ of the ramp measure
  return std::clamp((weight * cell - rest_volume) / area, -0.25 * dx, 0.25 * dx);
}

template <int D>
Field<float, D> mergedSurface(const InterfaceState<D>& state) {
  Field<float, D> surface(state.chi.grid(), state.band);
  const bool liquid = state.table.hasLiquid();
  for (int id = 0; id < state.table.size(); ++id) {
    const bool member = liquid ? state.table[id].kind == PhaseKind::kLiquid : id != 0;
    if (!member) continue;
    const RegionalLevelSet<D>& phi = state.phi[static_cast<std::size_t>(id)];
    phi.forEachCell([&](const Index<D>& c) { surface(c) = std::min(surface(c), phi.value(c)); });
  }
  return surface;
}

template struct InterfaceState<2>;
template struct InterfaceState<3>;
template double enclosedVolume<2>(const RegionalLevelSet<2>&, const Grid<2>&);
template double enclosedVolume<3>(const RegionalLevelSet<3>&, const Grid<3>&);
template double restVolumeShift<2>(const RegionalLevelSet<2>&, const Grid<2>&, double);
template double restVolumeShift<3>(const RegionalLevelSet<3>&, const Grid<3>&, double);
template Field<float, 2> mergedSurface<2>(const InterfaceState<2>&);
template Field<float, 3> mergedSurface<3>(const InterfaceState<3>&);

}  // namespace bubblesim
