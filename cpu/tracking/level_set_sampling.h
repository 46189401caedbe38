// \brief Catmull-Rom (cubic) interpolation of a regional level set and its gradient, for moving
// particles onto φ_i = 0. Linear interpolation would bias a convex interface inward by about
// κΔx²/8 at every correction (the paper does not say which interpolation it uses; the bias adds
// up over thousands of substeps), cubic interpolation keeps the MLS reconstruction's accuracy.
#pragma once

#include <algorithm>
#include <cmath>

#include "core/regions/regional_level_set.h"

namespace bubblesim::cpu {

// φ at cell c, c clamped to the grid (outside the stored box: +band, RegionalLevelSet::value).
template <int D>
double clampedValue(const RegionalLevelSet<D>& phi, const Grid<D>& grid, Index<D> c) {
  for (int a = 0; a < D; ++a) c[a] = std::clamp(c[a], 0, grid.resolution()[a] - 1);
  return static_cast<double>(phi.value(c));
}

// Catmull-Rom weights of the samples at -1, 0, 1, 2 for t in [0, 1], and their derivatives.
inline void catmullRomWeights(double t, double w[4], double dw[4]) {
  const double t2 = t * t, t3 = t2 * t;
  w[0] = 0.5 * (-t3 + 2 * t2 - t);
  w[1] = 0.5 * (3 * t3 - 5 * t2 + 2);
  w[2] = 0.5 * (-3 * t3 + 4 * t2 + t);
  w[3] = 0.5 * (t3 - t2);
  dw[0] = 0.5 * (-3 * t2 + 4 * t - 1);
  dw[1] = 0.5 * (9 * t2 - 10 * t);
  dw[2] = 0.5 * (-9 * t2 + 8 * t + 1);
  dw[3] = 0.5 * (3 * t2 - 2 * t);
}

// φ and ∇φ at world position x; samples outside the grid are clamped to its edge, outside the
// stored box they read +band (RegionalLevelSet::value).
template <int D>
double sampleLevelSet(const RegionalLevelSet<D>& phi, const Grid<D>& grid, const Vec<D>& x,
                      Vec<D>& gradient) {
  const Vec<D> g = grid.worldToCell(x);
  Index<D> base;
  double w[D][4], dw[D][4];
  for (int a = 0; a < D; ++a) {
    const double f = std::floor(g[a]);
    base[a] = static_cast<int>(f);
    catmullRomWeights(g[a] - f, w[a], dw[a]);
  }
  double value = 0.0;
  gradient.setZero();
  Index<D> k = Index<D>::Zero();  // stencil offset 0..3 per axis
  while (true) {
    const double v = clampedValue(phi, grid, Index<D>(base + k - Index<D>::Ones()));
    double weight = 1.0;
    for (int a = 0; a < D; ++a) weight *= w[a][k[a]];
    value += weight * v;
    for (int a = 0; a < D; ++a) {
      double d = dw[a][k[a]];
      for (int b = 0; b < D; ++b)
        if (b != a) d *= w[b][k[b]];
      gradient[a] += d * v;
    }
    int a = 0;
    for (; a < D; ++a) {
      if (++k[a] < 4) break;
      k[a] = 0;
    }
    if (a == D) break;
  }
  gradient /= grid.dx();
  return value;
}

}  // namespace bubblesim::cpu
