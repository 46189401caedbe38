// \brief Advection of the MLSLS particles (paper §4.2.1): positions by SSP-RK3 (Shu–Osher) in
// the MAC-interpolated u_G, normals by the predicted Dn/Dt = −(∇u)ᵀn with ∇u from central
// differences of the interpolated velocity, renormalised. The scene's CFL ≤ 2 keeps the motion
// per substep below r_N/2.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/flow/point_velocity.h"
#include "core/flow/views_of.h"
#include "cpu/tracking/mlsls_tracker.h"
#include "cpu/tracking/region_parallel.h"

namespace bubblesim::cpu {

MlslsSettings MlslsSettings::fromScene(const Scene& scene) {
  MlslsSettings s;
  s.particles_per_cell = scene.method.particles_per_cell;
  s.mls_radius = scene.method.mls_radius;
  s.removal_radius = scene.method.removal_radius;
  s.min_neighbours = scene.method.min_neighbours;
  s.max_surface_offset = scene.method.max_surface_offset;
  s.volume_correction = scene.method.volume_correction;
  s.seed = scene.seed;
  return s;
}

template <int D>
void ParticleAdvection<D>::snapOntoExactShapes(SimState<D>& state, int id) const {
  ParticleSet<D>& set = state.particles[static_cast<std::size_t>(id)];
  const double dx = state.grid.dx();
  if (id > 0) {
    snapToExactSurface<D>([&](std::size_t, const Vec<D>& x) { return exact_(id, x); }, dx, set);
    return;
  }
  // The ambient's surface near a particle: the nearest of the regions in the 3^D cells around it.
  const Field<std::int32_t, D>& chi = state.interfaces.chi;
  const Index<D> top = state.grid.resolution() - Index<D>::Ones();
  std::vector<std::vector<int>> nearby(set.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t p = 0; p < static_cast<std::ptrdiff_t>(set.size()); ++p) {
    const Index<D> c = state.grid.cellContaining(set.position[static_cast<std::size_t>(p)]);
    const Index<D> lo = (c - Index<D>::Ones()).cwiseMax(Index<D>::Zero());
    const Index<D> hi = (c + Index<D>::Ones()).cwiseMin(top);
    std::vector<int>& regions = nearby[static_cast<std::size_t>(p)];
    forEachIndexInBox<D>(lo, hi, [&](const Index<D>& k) {
      const int r = chi(k);
      if (r != 0 && std::find(regions.begin(), regions.end(), r) == regions.end())
        regions.push_back(r);
    });
  }
  snapToExactSurface<D>(
      [&](std::size_t p, const Vec<D>& x) {
        double nearest = std::numeric_limits<double>::infinity();
        for (int r : nearby[p]) nearest = std::min(nearest, exact_(r, x));
        // No region around: −inf, a NaN gradient, and Newton leaves the particle alone.
        return -nearest;
      },
      dx, set);
}

template <int D>
void ParticleAdvection<D>::initialize(SimState<D>& state) {
  state.particles.resize(state.interfaces.phi.size());
  for (std::size_t id = 0; id < state.interfaces.phi.size(); ++id) {
    state.particles[id] = seedParticles(state.interfaces.phi[id], state.grid, this->settings_,
                                        static_cast<int>(id), 0);
    if (exact_) snapOntoExactShapes(state, static_cast<int>(id));
  }
}

template <int D>
void ParticleAdvection<D>::run(SimState<D>& state, double dt) {
  const ConstMacView u = constView(state.velocity);
  const double h = 0.5 * state.grid.dx();
  forEachRegion(
      state.particles.size(), [&](std::size_t id) { return state.particles[id].size(); },
      [&](std::size_t id) {
        ParticleSet<D>& set = state.particles[id];
        const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(set.size());
#pragma omp parallel for schedule(static)
        for (std::ptrdiff_t p = 0; p < n; ++p) {
          Vec<D>& x = set.position[static_cast<std::size_t>(p)];
          Vec<D>& normal = set.normal[static_cast<std::size_t>(p)];
          // (∇u)ᵀn at the start point: column b holds ∂u/∂x_b.
          Vec<D> gradient_n;
          for (int b = 0; b < D; ++b) {
            Vec<D> offset = Vec<D>::Zero();
            offset[b] = h;
            gradient_n[b] =
                (velocityAt<D>(u, x + offset) - velocityAt<D>(u, x - offset)).dot(normal) / (2 * h);
          }
          x = rk3Step<D>(u, x, dt);
          const Vec<D> turned = normal - dt * gradient_n;
          if (turned.squaredNorm() > 0) normal = turned.normalized();
        }
      });
}

template class ParticleAdvection<2>;
template class ParticleAdvection<3>;

}  // namespace bubblesim::cpu
