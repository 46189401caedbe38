// \brief Interface-face curvature from the MLS particles (docs/method.md §5): at a face between
// cells of regions a (low side) and b (high side), x_θ = (1−θ)x_lo + θx_hi; κ_a and κ_b are
// averages of the curvatures of the MLS fits of the particles of E_a and E_b within Δx of x_θ, each
// at its own particle, weighted (1 − d²/Δx²)³ by the distance d to x_θ; the face gets ½(κ_b − κ_a)
// (the jump's sign convention of the level-set twin, cpu/tracking/levelset_curvature.cpp). Where
// the paper evaluates the fit of the one particle closest to x_θ, and with its quadratic fit: the
// fits are circle-consistent (cpu/tracking/mls_surface.h: no t⁴ bias on circles and spheres) and
// averaged, which took the static drop's spurious currents (La = 12000, 32², τ ≈ 0.1) from 1.3e-3
// to 1.2e-5 (docs/validation.md). Averaging over 2Δx smooths more on a circle but lets grid-scale
// waves grow in the static drop (their capillary restoring force is smoothed away). Without a
// particle within Δx, the closest within the band; without one there, the level-set curvature.
// Each particle's curvature comes from the fit grid_to_particle made of it this substep where
// that stage kept it (SimState::particle_curvature, docs/method.md §5), else from a fit here.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/flow/interface_fraction.h"
#include "cpu/tracking/levelset_tracker.h"
#include "cpu/tracking/mls_surface.h"
#include "cpu/tracking/mlsls_tracker.h"
#include "cpu/tracking/region_parallel.h"

namespace bubblesim::cpu {
namespace {

template <int D>
struct InterfaceFace {
  int axis;
  std::size_t face;
  Index<D> lo, hi;
  Vec<D> x_theta;
  int region[2];  // low side, high side
};

// The interior faces between cells of different regions with their x_θ, in face order (axis,
// then linear index): each thread scans a contiguous range of faces, and the ranges are joined in
// order, so the list is the same for any thread count.
template <int D>
std::vector<InterfaceFace<D>> interfaceFaces(const Grid<D>& grid, const InterfaceState<D>& in) {
  std::vector<InterfaceFace<D>> faces;
  for (int axis = 0; axis < D; ++axis) {
    const std::ptrdiff_t count = static_cast<std::ptrdiff_t>(grid.faceCount(axis));
    std::vector<std::vector<InterfaceFace<D>>> ranges;
#pragma omp parallel
    {
#pragma omp single
      ranges.resize(static_cast<std::size_t>(omp_get_num_threads()));
      std::vector<InterfaceFace<D>>& mine = ranges[static_cast<std::size_t>(omp_get_thread_num())];
#pragma omp for schedule(static)
      for (std::ptrdiff_t n = 0; n < count; ++n) {
        const std::size_t f = static_cast<std::size_t>(n);
        const Index<D> hi = grid.faceFromLinear(axis, f);
        if (hi[axis] == 0 || hi[axis] == grid.resolution()[axis]) continue;
        Index<D> lo = hi;
        lo[axis] -= 1;
        const int a = in.chi(lo), b = in.chi(hi);
        if (a == b) continue;
        const double theta = interfaceFraction(in.phi_global(lo), in.phi_global(hi));
        mine.push_back({axis,
                        f,
                        lo,
                        hi,
                        (1 - theta) * grid.cellCenter(lo) + theta * grid.cellCenter(hi),
                        {a, b}});
      }
    }
    for (const auto& range : ranges) faces.insert(faces.end(), range.begin(), range.end());
  }
  return faces;
}

}  // namespace

template <int D>
void MlsCurvature<D>::run(SimState<D>& state, double) {
  const Grid<D>& grid = state.grid;
  const InterfaceState<D>& in = state.interfaces;
  const double dx = grid.dx();
  if (state.interface_curvature.grid().cellCount() != grid.cellCount())
    state.interface_curvature = MacField<D>(grid);
  const std::vector<InterfaceFace<D>> faces = interfaceFaces(grid, in);
  std::vector<char> touched(state.particles.size(), 0);
  for (const InterfaceFace<D>& face : faces)
    touched[static_cast<std::size_t>(face.region[0])] =
        touched[static_cast<std::size_t>(face.region[1])] = 1;
  for (int axis = 0; axis < D; ++axis) {
    std::vector<float>& out = state.interface_curvature.component(axis);
    std::fill(out.begin(), out.end(), 0.0f);
  }
  // Each particle's curvature: its own circle-consistent fit, at itself (regions on a face only),
  // as grid_to_particle fitted it this substep, else fitted here.
  const std::size_t regions = state.particles.size();
  std::vector<NeighbourGrid<D>> bins(regions);
  std::vector<std::vector<double>> own(regions);
  const double r_mls = this->settings_.mls_radius * dx;
  const bool fitted = state.particle_curvature_substep == state.substep &&
                      state.particle_curvature.size() == regions;
  std::vector<std::size_t> reused_in(regions, 0);
  forEachRegion(
      regions,
      [&](std::size_t region) { return touched[region] ? state.particles[region].size() : 0; },
      [&](std::size_t region) {
        if (!touched[region]) return;
        const ParticleSet<D>& set = state.particles[region];
        bins[region] = NeighbourGrid<D>(grid, set.position);
        if (fitted && state.particle_curvature[region].size() == set.size())
          own[region].swap(state.particle_curvature[region]);
        else
          own[region].assign(set.size(), std::numeric_limits<double>::quiet_NaN());
        std::size_t reused = 0;
#pragma omp parallel for schedule(dynamic, 64) reduction(+ : reused)
        for (std::ptrdiff_t p = 0; p < static_cast<std::ptrdiff_t>(set.size()); ++p) {
          const std::size_t q = static_cast<std::size_t>(p);
          if (!std::isnan(own[region][q])) {
            ++reused;
            continue;
          }
          const MlsFit<D> fit = fitMls(set, bins[region], q, r_mls, dx, MlsExtent::kPoints);
          own[region][q] =
              projectOntoMls(fit, set.position[q], MlsModel::kCircleConsistent).curvature;
        }
        reused_in[region] = reused;
      });
  std::size_t reused = 0;
  for (std::size_t n : reused_in) reused += n;
  state.particle_curvature_substep = -1;  // consumed

  const double r_avg = dx;
  const std::ptrdiff_t count = static_cast<std::ptrdiff_t>(faces.size());
#pragma omp parallel for schedule(dynamic, 256)
  for (std::ptrdiff_t k = 0; k < count; ++k) {
    const InterfaceFace<D>& face = faces[static_cast<std::size_t>(k)];
    double kappa[2];
    for (int side = 0; side < 2; ++side) {
      const std::size_t region = static_cast<std::size_t>(face.region[side]);
      double sum = 0.0, total = 0.0;
      bins[region].forEachWithin(face.x_theta, r_avg, [&](std::uint32_t q, double d2) {
        const double w = std::pow(1.0 - d2 / (r_avg * r_avg), 3);
        sum += w * own[region][q];
        total += w;
      });
      if (total > 0) {
        kappa[side] = sum / total;
      } else if (const std::int64_t q =
                     bins[region].closest(face.x_theta, static_cast<double>(in.band));
                 q >= 0) {
        kappa[side] = own[region][static_cast<std::size_t>(q)];
      } else {
        kappa[side] = levelSetCurvature(in.phi[region], grid, side == 0 ? face.lo : face.hi);
      }
      kappa[side] = std::clamp(kappa[side], -1.0 / dx, 1.0 / dx);
    }
    state.interface_curvature.component(face.axis)[face.face] =
        static_cast<float>(0.5 * (kappa[1] - kappa[0]));
  }
  this->diagnostics_ = {{"reused_fits", static_cast<double>(reused)}};
}

template class MlsCurvature<2>;
template class MlsCurvature<3>;

}  // namespace bubblesim::cpu
