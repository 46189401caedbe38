// \brief u_G at a world point (MAC interpolation, core/flow/mac_interpolation.h) and the SSP-RK3
// (Shu–Osher) step of a point carried by it: the MLSLS particles (paper §4.2.1) and the film
// particles (appendix C.1) move with it.
#pragma once

#include "core/flow/mac_interpolation.h"
#include "core/grid/grid.h"

namespace bubblesim {

template <int D>
Vec<D> velocityAt(const ConstMacView& u, const Vec<D>& x) {
  double world[3] = {0.0, 0.0, 0.0}, g[3], v[3];
  for (int a = 0; a < D; ++a) world[a] = x[a];
  gridCoordinate(u.shape, world, g);
  sampleVelocityAt(u, g, v);
  Vec<D> out;
  for (int a = 0; a < D; ++a) out[a] = v[a];
  return out;
}

template <int D>
Vec<D> rk3Step(const ConstMacView& u, const Vec<D>& x, double dt) {
  const Vec<D> x1 = x + dt * velocityAt<D>(u, x);
  const Vec<D> x2 = 0.75 * x + 0.25 * (x1 + dt * velocityAt<D>(u, x1));
  return x / 3.0 + 2.0 / 3.0 * (x2 + dt * velocityAt<D>(u, x2));
}

}  // namespace bubblesim
