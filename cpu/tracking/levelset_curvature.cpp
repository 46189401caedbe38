// \brief Level-set curvature κ = ∇·(∇φ/|∇φ|) by central differences (the baseline of the paper's
// appendix E), and the interface-face curvature the projection's jump k·γ·κ uses (docs/method.md
// §5): at a face between cells of regions a (low side) and b (high side), ½(κ_b − κ_a) with κ_r
// region r's convex-positive curvature at x_θ, θ = φ_G(lo) / (φ_G(lo) + φ_G(hi)): from central
// differences at lo and hi linearly interpolated to x_θ, or (method.levelset.curvature
// "height_functions") from the heights of the zero set around x_θ, with central differences
// where a column has no crossing.
#include <algorithm>
#include <cmath>

#include "core/flow/interface_fraction.h"
#include "cpu/tracking/height_function_curvature.h"
#include "cpu/tracking/level_set_sampling.h"
#include "cpu/tracking/levelset_tracker.h"

namespace bubblesim::cpu {

template <int D>
double levelSetCurvature(const RegionalLevelSet<D>& phi, const Grid<D>& grid, const Index<D>& c) {
  const double dx = grid.dx();
  const auto at = [&](const Index<D>& k) { return clampedValue(phi, grid, k); };
  const double centre = at(c);
  double g[D], h[D][D];
  for (int a = 0; a < D; ++a) {
    Index<D> p = c, m = c;
    p[a] += 1;
    m[a] -= 1;
    const double vp = at(p), vm = at(m);
    g[a] = (vp - vm) / (2 * dx);
    h[a][a] = (vp - 2 * centre + vm) / (dx * dx);
    for (int b = a + 1; b < D; ++b) {
      Index<D> pp = p, pm = p, mp = m, mm = m;
      pp[b] += 1;
      pm[b] -= 1;
      mp[b] += 1;
      mm[b] -= 1;
      h[a][b] = h[b][a] = (at(pp) - at(pm) - at(mp) + at(mm)) / (4 * dx * dx);
    }
  }
  double g2 = 0, trace = 0, ghg = 0;
  for (int a = 0; a < D; ++a) {
    g2 += g[a] * g[a];
    trace += h[a][a];
    for (int b = 0; b < D; ++b) ghg += g[a] * h[a][b] * g[b];
  }
  if (g2 < 1e-12) return 0.0;
  const double kappa = (g2 * trace - ghg) / (g2 * std::sqrt(g2));
  return std::clamp(kappa, -1.0 / dx, 1.0 / dx);
}

template <int D>
void computeInterfaceCurvature(SimState<D>& state, LevelSetCurvatureScheme scheme) {
  const Grid<D>& grid = state.grid;
  const InterfaceState<D>& in = state.interfaces;
  if (state.interface_curvature.grid().cellCount() != grid.cellCount())
    state.interface_curvature = MacField<D>(grid);
  for (int axis = 0; axis < D; ++axis) {
    std::vector<float>& out = state.interface_curvature.component(axis);
    const std::ptrdiff_t faces = static_cast<std::ptrdiff_t>(out.size());
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t f = 0; f < faces; ++f) {
      const Index<D> hi = grid.faceFromLinear(axis, static_cast<std::size_t>(f));
      out[f] = 0.0f;
      if (hi[axis] == 0 || hi[axis] == grid.resolution()[axis]) continue;  // domain boundary
      Index<D> lo = hi;
      lo[axis] -= 1;
      const int a = in.chi(lo), b = in.chi(hi);
      if (a == b) continue;
      const double theta = interfaceFraction(in.phi_global(lo), in.phi_global(hi));
      const Vec<D> x_theta = (1 - theta) * grid.cellCenter(lo) + theta * grid.cellCenter(hi);
      double kappa[2];
      for (int side = 0; side < 2; ++side) {
        const RegionalLevelSet<D>& phi = in.phi[static_cast<std::size_t>(side == 0 ? a : b)];
        const std::optional<double> heights = scheme == LevelSetCurvatureScheme::kHeightFunctions
                                                  ? heightFunctionCurvature(phi, grid, x_theta)
                                                  : std::nullopt;
        kappa[side] = heights ? std::clamp(*heights, -1.0 / grid.dx(), 1.0 / grid.dx())
                              : (1 - theta) * levelSetCurvature(phi, grid, lo) +
                                    theta * levelSetCurvature(phi, grid, hi);
      }
      out[f] = static_cast<float>(0.5 * (kappa[1] - kappa[0]));
    }
  }
}

template double levelSetCurvature<2>(const RegionalLevelSet<2>&, const Grid<2>&, const Index<2>&);
template double levelSetCurvature<3>(const RegionalLevelSet<3>&, const Grid<3>&, const Index<3>&);
template void computeInterfaceCurvature<2>(SimState<2>&, LevelSetCurvatureScheme);
template void computeInterfaceCurvature<3>(SimState<3>&, LevelSetCurvatureScheme);

}  // namespace bubblesim::cpu
