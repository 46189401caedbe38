// \brief Interface-face curvature from the MLS particles (METHOD.md §5): at a face between cells
// of regions a (low side) and b (high side), x_θ = (1−θ)x_lo + θx_hi; κ_a and κ_b are the
// curvatures of the MLS fits at the particles of E_a and E_b closest to x_θ, evaluated at x_θ's
// projection onto each fit; the face gets ½(κ_b − κ_a) (the jump's sign convention of the
// level-set twin, cpu/tracking/levelset_curvature.cpp, which also serves as the fallback when a
// region has no particle near x_θ).
#include <algorithm>
#include <vector>

#include "cpu/flow/face_density.h"
#include "cpu/tracking/levelset_tracker.h"
#include "cpu/tracking/mls_surface.h"
#include "cpu/tracking/mlsls_tracker.h"

namespace bubblesim::cpu {
namespace {

template <int D>
struct InterfaceFace {
  int axis;
  std::size_t face;
  Index<D> lo, hi;
  Vec<D> x_theta;
  int region[2];            // low side, high side
  std::int64_t closest[2];  // particle of each region nearest x_θ, or -1
};

}  // namespace

template <int D>
void MlsCurvature<D>::run(SimState<D>& state, double) {
  const Grid<D>& grid = state.grid;
  const InterfaceState<D>& in = state.interfaces;
  const double dx = grid.dx();
  if (state.interface_curvature.grid().cellCount() != grid.cellCount())
    state.interface_curvature = MacField<D>(grid);
  std::vector<InterfaceFace<D>> faces;
  for (int axis = 0; axis < D; ++axis) {
    std::vector<float>& out = state.interface_curvature.component(axis);
    std::fill(out.begin(), out.end(), 0.0f);
    for (std::size_t f = 0; f < out.size(); ++f) {
      const Index<D> hi = grid.faceFromLinear(axis, f);
      if (hi[axis] == 0 || hi[axis] == grid.resolution()[axis]) continue;
      Index<D> lo = hi;
      lo[axis] -= 1;
      const int a = in.chi(lo), b = in.chi(hi);
      if (a == b) continue;
      const double theta = interfaceFraction(in.phi_global(lo), in.phi_global(hi));
      faces.push_back({axis,
                       f,
                       lo,
                       hi,
                       (1 - theta) * grid.cellCenter(lo) + theta * grid.cellCenter(hi),
                       {a, b},
                       {-1, -1}});
    }
  }
  std::vector<NeighbourGrid<D>> bins;
  bins.reserve(state.particles.size());
  for (const ParticleSet<D>& set : state.particles) bins.emplace_back(grid, set.position);

  const std::ptrdiff_t count = static_cast<std::ptrdiff_t>(faces.size());
#pragma omp parallel for schedule(dynamic, 256)
  for (std::ptrdiff_t k = 0; k < count; ++k) {
    InterfaceFace<D>& face = faces[static_cast<std::size_t>(k)];
    for (int side = 0; side < 2; ++side)
      face.closest[side] = bins[static_cast<std::size_t>(face.region[side])].closest(
          face.x_theta, static_cast<double>(in.band));
  }
  // One fit per distinct (region, particle).
  std::vector<std::vector<std::int32_t>> slot(state.particles.size());
  std::vector<std::pair<int, std::size_t>> fitted;
  for (InterfaceFace<D>& face : faces)
    for (int side = 0; side < 2; ++side) {
      if (face.closest[side] < 0) continue;
      std::vector<std::int32_t>& s = slot[static_cast<std::size_t>(face.region[side])];
      if (s.empty())
        s.assign(state.particles[static_cast<std::size_t>(face.region[side])].size(), -1);
      std::int32_t& k = s[static_cast<std::size_t>(face.closest[side])];
      if (k < 0) {
        k = static_cast<std::int32_t>(fitted.size());
        fitted.emplace_back(face.region[side], static_cast<std::size_t>(face.closest[side]));
      }
    }
  std::vector<MlsFit<D>> fits(fitted.size());
#pragma omp parallel for schedule(dynamic, 64)
  for (std::ptrdiff_t k = 0; k < static_cast<std::ptrdiff_t>(fitted.size()); ++k) {
    const auto [region, p] = fitted[static_cast<std::size_t>(k)];
    fits[static_cast<std::size_t>(k)] =
        fitMls(state.particles[static_cast<std::size_t>(region)],
               bins[static_cast<std::size_t>(region)], p, this->settings_.mls_radius * dx, dx);
  }
#pragma omp parallel for schedule(dynamic, 256)
  for (std::ptrdiff_t k = 0; k < count; ++k) {
    const InterfaceFace<D>& face = faces[static_cast<std::size_t>(k)];
    double kappa[2];
    for (int side = 0; side < 2; ++side) {
      const std::size_t region = static_cast<std::size_t>(face.region[side]);
      if (face.closest[side] >= 0) {
        const MlsFit<D>& fit = fits[static_cast<std::size_t>(
            slot[region][static_cast<std::size_t>(face.closest[side])])];
        kappa[side] = projectOntoMls(fit, face.x_theta).curvature;
      } else {
        kappa[side] = levelSetCurvature(in.phi[region], grid, side == 0 ? face.lo : face.hi);
      }
      kappa[side] = std::clamp(kappa[side], -1.0 / dx, 1.0 / dx);
    }
    state.interface_curvature.component(face.axis)[face.face] =
        static_cast<float>(0.5 * (kappa[1] - kappa[0]));
  }
}

template class MlsCurvature<2>;
template class MlsCurvature<3>;

}  // namespace bubblesim::cpu
