#include "cpu/tracking/height_function_curvature.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "cpu/tracking/level_set_sampling.h"

namespace bubblesim::cpu {
namespace {

constexpr int kReach = 4;  // cells searched along a column on either side of x

// The axis along which φ changes most at x (central differences at the nearest cell), and the
// sign of φ's change along it (+1: the region lies towards −m).
template <int D>
void dominantAxis(const RegionalLevelSet<D>& phi, const Grid<D>& grid, const Index<D>& c, int& m,
                  double& sign) {
  double best = -1.0;
  for (int a = 0; a < D; ++a) {
    Index<D> p = c, q = c;
    p[a] += 1;
    q[a] -= 1;
    const double g = clampedValue(phi, grid, p) - clampedValue(phi, grid, q);
    if (std::abs(g) > best) {
      best = std::abs(g);
      m = a;
      sign = g >= 0 ? 1.0 : -1.0;
    }
  }
}

// Where φ crosses 0 between lo and lo + e_m (a fraction of dx): the root of the cubic through φ at
// lo − e_m … lo + 2e_m by Newton from the linear estimate, which it keeps where a neighbour is off
// the band (clamped) or the cubic's root leaves the bracket. Linear crossings err by φ''dx²/8,
// and their column-to-column variation is amplified by h'' (1/dx²).
template <int D>
double crossingFraction(const RegionalLevelSet<D>& phi, const Grid<D>& grid, const Index<D>& lo,
                        int m, double a, double b) {
  const double linear = a / (a - b);
  Index<D> before = lo, after = lo;
  before[m] -= 1;
  after[m] += 2;
  if (before[m] < 0 || after[m] >= grid.resolution()[m]) return linear;
  const double p0 = clampedValue(phi, grid, before), p3 = clampedValue(phi, grid, after);
  const double band = static_cast<double>(phi.band());
  if (std::abs(p0) >= band || std::abs(p3) >= band) return linear;
  // Lagrange cubic through t = −1, 0, 1, 2.
  const auto value = [&](double t) {
    return -p0 * t * (t - 1) * (t - 2) / 6 + a * (t + 1) * (t - 1) * (t - 2) / 2 -
           b * (t + 1) * t * (t - 2) / 2 + p3 * (t + 1) * t * (t - 1) / 6;
  };
  double t = linear;
  for (int it = 0; it < 8; ++it) {
    const double eps = 1e-6;
    const double slope = (value(t + eps) - value(t - eps)) / (2 * eps);
    if (!(std::abs(slope) > 0)) return linear;
    t -= value(t) / slope;
  }
  return t >= 0 && t <= 1 ? t : linear;
}

// The zero crossing of the column through `base` along m closest to x[m] (world coordinate),
// where φ goes from < 0 to >= 0 in the direction `sign` (the region's own side); none within
// kReach cells.
template <int D>
std::optional<double> columnHeight(const RegionalLevelSet<D>& phi, const Grid<D>& grid,
                                   Index<D> base, int m, double sign, double x_m) {
  const int centre = base[m];
  double best = std::numeric_limits<double>::infinity(), height = 0.0;
  for (int k = centre - kReach; k < centre + kReach; ++k) {
    Index<D> lo = base, hi = base;
    lo[m] = k;
    hi[m] = k + 1;
    if (lo[m] < 0 || hi[m] >= grid.resolution()[m]) continue;
    const double a = clampedValue(phi, grid, lo), b = clampedValue(phi, grid, hi);
    const bool crossing = sign > 0 ? (a < 0 && b >= 0) : (a >= 0 && b < 0);
    if (!crossing) continue;
    const double h = grid.cellCenter(lo)[m] + crossingFraction(phi, grid, lo, m, a, b) * grid.dx();
    if (std::abs(h - x_m) < best) {
      best = std::abs(h - x_m);
      height = h;
    }
  }
  if (!std::isfinite(best)) return std::nullopt;
  return height;
}

}  // namespace

template <int D>
std::optional<double> heightFunctionCurvature(const RegionalLevelSet<D>& phi, const Grid<D>& grid,
                                              const Vec<D>& x) {
  const double dx = grid.dx();
  const Index<D> c = grid.cellContaining(x);
  int m = 0;
  double sign = 1.0;
  dominantAxis(phi, grid, c, m, sign);
  // Heights h[i][j] of the columns at tangential offsets (i − 1, j − 1) cells.
  std::array<std::array<double, 3>, 3> h{};
  int tangent[2] = {-1, -1};
  for (int a = 0, t = 0; a < D; ++a)
    if (a != m) tangent[t++] = a;
  const int span_j = D == 3 ? 3 : 1;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < span_j; ++j) {
      Index<D> base = c;
      base[tangent[0]] += i - 1;
      if (D == 3) base[tangent[1]] += j - 1;
      const std::optional<double> height = columnHeight(phi, grid, base, m, sign, x[m]);
      if (!height) return std::nullopt;
      h[i][j] = *height;
    }
  // Central differences of h (in cells of dx). The outward normal points along sign·e_m, and the
  // surface bends towards the region where h'' has the opposite sign.
  if constexpr (D == 2) {
    const double h1 = (h[2][0] - h[0][0]) / (2 * dx);
    const double h2 = (h[2][0] - 2 * h[1][0] + h[0][0]) / (dx * dx);
    return -sign * h2 / std::pow(1 + h1 * h1, 1.5);
  } else {
    const double hx = (h[2][1] - h[0][1]) / (2 * dx), hy = (h[1][2] - h[1][0]) / (2 * dx);
    const double hxx = (h[2][1] - 2 * h[1][1] + h[0][1]) / (dx * dx);
    const double hyy = (h[1][2] - 2 * h[1][1] + h[1][0]) / (dx * dx);
    const double hxy = (h[2][2] - h[2][0] - h[0][2] + h[0][0]) / (4 * dx * dx);
    return -sign * (hxx * (1 + hy * hy) + hyy * (1 + hx * hx) - 2 * hxy * hx * hy) /
           std::pow(1 + hx * hx + hy * hy, 1.5);
  }
}

template std::optional<double> heightFunctionCurvature<2>(const RegionalLevelSet<2>&,
                                                          const Grid<2>&, const Vec<2>&);
template std::optional<double> heightFunctionCurvature<3>(const RegionalLevelSet<3>&,
                                                          const Grid<3>&, const Vec<3>&);

}  // namespace bubblesim::cpu
