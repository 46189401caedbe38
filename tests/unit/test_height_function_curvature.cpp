// cpu/tracking/height_function_curvature: the curvature of the zero level set from its heights.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <vector>

#include "cpu/tracking/height_function_curvature.h"
#include "cpu/tracking/levelset_tracker.h"

namespace bubblesim::cpu {
namespace {

constexpr double kPi = 3.14159265358979323846;

template <int D>
RegionalLevelSet<D> levelSet(const Grid<D>& grid, const std::function<double(const Vec<D>&)>& f,
                             float band) {
  RegionalLevelSet<D> phi(grid, Index<D>::Zero(), grid.resolution(), band);
  phi.forEachCell(
      [&](const Index<D>& c) { phi.set(c, static_cast<float>(f(grid.cellCenter(c)))); });
  return phi;
}

// The largest relative error of the height-function curvature at 64 points of a circle of
// radius R = ratio·Δx, and of the same with φ = the distance times a positive factor (the zero
// set unchanged, φ no longer a distance).
struct CircleErrors {
  double distance = 0, scaled = 0, central_scaled = 0;
};

CircleErrors circleErrors(double ratio) {
  const int n = 64;
  const Grid<2> grid(Vec<2>::Zero(), 1.0 / n, Index<2>::Constant(n));
  const double dx = grid.dx(), radius = ratio * dx;
  const Vec<2> centre(0.5 + 0.13 * dx, 0.5 - 0.31 * dx);
  const auto distance = [&](const Vec<2>& x) { return (x - centre).norm() - radius; };
  const auto scaled = [&](const Vec<2>& x) {
    return distance(x) * (1.0 + 0.4 * std::sin(7 * x[0]) * std::cos(5 * x[1]));
  };
  const RegionalLevelSet<2> a = levelSet<2>(grid, distance, 5 * dx);
  const RegionalLevelSet<2> b = levelSet<2>(grid, scaled, 5 * dx);
  CircleErrors e;
  for (int k = 0; k < 64; ++k) {
    const double t = 2 * kPi * (k + 0.37) / 64;
    const Vec<2> x = centre + radius * Vec<2>(std::cos(t), std::sin(t));
    const std::optional<double> ka = heightFunctionCurvature(a, grid, x);
    const std::optional<double> kb = heightFunctionCurvature(b, grid, x);
    EXPECT_TRUE(ka && kb) << t;
    if (!ka || !kb) continue;
    e.distance = std::max(e.distance, std::abs(*ka * radius - 1));
    e.scaled = std::max(e.scaled, std::abs(*kb * radius - 1));
    const double central = levelSetCurvature(b, grid, grid.cellContaining(x));
    e.central_scaled = std::max(e.central_scaled, std::abs(central * radius - 1));
  }
  return e;
}

}  // namespace

// Second order, and the zero set alone counts: scaling φ by a varying positive factor leaves
// the heights' curvature as it was, where ∇·(∇φ/|∇φ|) at a cell off the zero set moves by tens
// of percent.
TEST(TestHeightFunctionCurvature, CircleCurvatureConvergesAndFollowsTheZeroSetAlone) {
  const CircleErrors coarse = circleErrors(8), fine = circleErrors(16);
  std::printf("R/dx 8: %.3e (scaled phi %.3e, central %.3e); 16: %.3e (%.3e, %.3e)\n",
              coarse.distance, coarse.scaled, coarse.central_scaled, fine.distance, fine.scaled,
              fine.central_scaled);
  EXPECT_LT(coarse.distance, 2e-2);
  EXPECT_LT(fine.distance, coarse.distance / 3);  // second order: 4 in theory
  EXPECT_LT(fine.scaled, 2 * fine.distance + 2e-3);
  EXPECT_GT(fine.central_scaled, 10 * fine.scaled);
}

// The largest relative error of 2/R at points of a sphere of radius ratio·Δx, for the region
// inside and for its complement (whose convex-positive curvature is −2/R), in the directions
// given.
double sphereError(double ratio, const std::vector<Vec<3>>& directions) {
  const int n = static_cast<int>(4 * ratio);
  const Grid<3> grid(Vec<3>::Zero(), 1.0 / n, Index<3>::Constant(n));
  const double dx = grid.dx(), radius = ratio * dx;
  const Vec<3> centre(0.5, 0.5 + 0.2 * dx, 0.5 - 0.1 * dx);
  const auto inside = [&](const Vec<3>& x) { return (x - centre).norm() - radius; };
  const auto outside = [&](const Vec<3>& x) { return radius - (x - centre).norm(); };
  const RegionalLevelSet<3> a = levelSet<3>(grid, inside, 5 * dx);
  const RegionalLevelSet<3> b = levelSet<3>(grid, outside, 5 * dx);
  double worst = 0;
  for (const Vec<3>& dir : directions) {
    const Vec<3> x = centre + radius * dir.normalized();
    const std::optional<double> ka = heightFunctionCurvature(a, grid, x);
    const std::optional<double> kb = heightFunctionCurvature(b, grid, x);
    EXPECT_TRUE(ka && kb) << dir.transpose();
    if (!ka || !kb) continue;
    worst = std::max({worst, std::abs(*ka * radius / 2 - 1), std::abs(*kb * radius / 2 + 1)});
  }
  return worst;
}

// A sphere in 3D, with the region's sign: second order along an axis, a face diagonal and a
// generic direction. Near the body diagonal (both slopes of the graph near 1) the 3×3 stencil
// converges late: 0.6% at R/Δx = 32 (several percent at 8 and 16).
TEST(TestHeightFunctionCurvature, SphereGivesTwoOverRWithTheRegionsSign) {
  const std::vector<Vec<3>> generic = {Vec<3>(1, 0, 0), Vec<3>(0, -1, 0), Vec<3>(1, 0, 1),
                                       Vec<3>(-0.3, 0.8, 0.52)};
  const double coarse = sphereError(8, generic), fine = sphereError(16, generic);
  const double diagonal = sphereError(32, {Vec<3>(1, 1, 1), Vec<3>(1, 1, 0.9)});
  std::printf("sphere R/dx 8: %.3e, 16: %.3e; body diagonal at 32: %.3e\n", coarse, fine, diagonal);
  EXPECT_LT(coarse, 1e-2);
  EXPECT_LT(fine, coarse / 3);  // second order: 4 in theory
  EXPECT_LT(diagonal, 1e-2);
}

// A disc of 1.2 cells: a neighbouring column misses it, so there is no curvature and the caller
// falls back to central differences.
TEST(TestHeightFunctionCurvature, NoCrossingInAColumnGivesNone) {
  const int n = 32;
  const Grid<2> grid(Vec<2>::Zero(), 1.0 / n, Index<2>::Constant(n));
  const double dx = grid.dx();
  // A disc of radius 1.2 cells: its neighbouring columns miss it.
  const auto dot = [&](const Vec<2>& x) { return (x - Vec<2>(0.5, 0.5)).norm() - 1.2 * dx; };
  const RegionalLevelSet<2> phi = levelSet<2>(grid, dot, 5 * dx);
  EXPECT_FALSE(heightFunctionCurvature(phi, grid, Vec<2>(0.5 + 1.2 * dx, 0.5)).has_value());
}

}  // namespace bubblesim::cpu
