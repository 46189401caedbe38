// The interfacial flow's surface operators (cpu/film/surface_sph.h): exactness where each kind
// claims it, and convergence on a sphere and a torus (the full study:
// tools/study_surface_operators.cpp, docs/validation.md "Surface operators").
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/grid/math_constants.h"
#include "cpu/film/surface_sph.h"
#include "tests/support/surface_samples.h"

namespace bubblesim {
namespace {

using cpu::SurfaceOperator;
using cpu::SurfaceSph;

// A jittered lattice on the plane z = 0.3 with normals +z: `side` points a side, spacing s.
testing::SurfaceSample<3> jitteredPlane(int side, double s, unsigned seed) {
  testing::SurfaceSample<3> p;
  p.spacing = s;
  std::mt19937 draw(seed);
  std::uniform_real_distribution<double> shift(-0.3 * s, 0.3 * s);
  for (int j = 0; j < side; ++j)
    for (int i = 0; i < side; ++i) {
      p.position.emplace_back(i * s + shift(draw), j * s + shift(draw), 0.3);
      p.normal.push_back(Vec<3>::UnitZ());
      p.curvature.push_back(0.0);
    }
  return p;
}

// Points at least one support from the lattice's edge.
bool interior(const Vec<3>& x, int side, double s, double support) {
  const double far = (side - 1) * s;
  return x[0] > support && x[1] > support && x[0] < far - support && x[1] < far - support;
}

TEST(TestSurfaceSph, LeastSquaresIsExactForAQuadraticOnThePlane) {
  const int side = 30;
  const double s = 0.1, support = 3.0 * s;
  const auto plane = jitteredPlane(side, s, 3);
  const SurfaceSph<3> sph(plane.position, plane.normal, support, SurfaceOperator::kLeastSquares);
  EXPECT_EQ(sph.fallbacks(), 0u);
  std::vector<double> f;
  for (const Vec<3>& x : plane.position)
    f.push_back(1.0 + 2.0 * x[0] - x[1] + 0.5 * x[0] * x[0] + x[0] * x[1] - 1.5 * x[1] * x[1]);
  const auto grad = sph.gradient(f);
  const auto lap = sph.laplacian(f);
  int checked = 0;
  for (std::size_t i = 0; i < plane.position.size(); ++i) {
    const Vec<3>& x = plane.position[i];
    if (!interior(x, side, s, support)) continue;
    ++checked;
    const Vec<3> exact(2.0 + x[0] + x[1], -1.0 + x[0] - 3.0 * x[1], 0.0);
    EXPECT_LT((grad[i] - exact).norm(), 1e-9);
    EXPECT_NEAR(lap[i], 1.0 - 3.0, 1e-8);
  }
  EXPECT_GT(checked, 300);
}

TEST(TestSurfaceSph, CorrectedSphIsExactForALinearFieldOnThePlane) {
  const int side = 30;
  const double s = 0.1, support = 3.0 * s;
  const auto plane = jitteredPlane(side, s, 5);
  const SurfaceSph<3> sph(plane.position, plane.normal, support, SurfaceOperator::kCorrectedSph);
  const SurfaceSph<3> plain(plane.position, plane.normal, support, SurfaceOperator::kSph);
  std::vector<double> f;
  std::vector<Vec<3>> v;
  for (const Vec<3>& x : plane.position) {
    f.push_back(0.5 - 3.0 * x[0] + 2.0 * x[1]);
    v.emplace_back(2.0 * x[0] - x[1], 0.5 * x[0] + x[1], 0.0);  // divergence 3
  }
  const auto grad = sph.gradient(f), plain_grad = plain.gradient(f);
  const auto div = sph.divergence(v);
  double plain_error = 0.0;
  for (std::size_t i = 0; i < plane.position.size(); ++i) {
    if (!interior(plane.position[i], side, s, support)) continue;
    EXPECT_LT((grad[i] - Vec<3>(-3.0, 2.0, 0.0)).norm(), 1e-9);
    EXPECT_NEAR(div[i], 3.0, 1e-9);
    plain_error = std::max(plain_error, (plain_grad[i] - Vec<3>(-3.0, 2.0, 0.0)).norm());
  }
  // The paper's uncorrected sum is not exact on disordered points (the study's point).
  EXPECT_GT(plain_error, 1e-2);
}

// Relative L2 error of the Laplace–Beltrami and of the gradient of f on a sampling.
template <int D>
std::pair<double, double> laplacianAndGradientErrors(const testing::SurfaceSample<D>& s,
                                                     SurfaceOperator kind) {
  using F = testing::TestFunction<D>;
  const SurfaceSph<D> sph(s.position, s.normal, 3.0 * s.spacing, kind);
  std::vector<double> f;
  for (const Vec<D>& x : s.position) f.push_back(F::value(x));
  const auto lap = sph.laplacian(f);
  const auto grad = sph.gradient(f);
  double el = 0.0, xl = 0.0, eg = 0.0, xg = 0.0;
  for (std::size_t i = 0; i < s.position.size(); ++i) {
    const double l = F::laplaceBeltrami(s.position[i], s.normal[i], s.curvature[i]);
    const Vec<D> g = F::surfaceGradient(s.position[i], s.normal[i]);
    el += (lap[i] - l) * (lap[i] - l);
    xl += l * l;
    eg += (grad[i] - g).squaredNorm();
    xg += g.squaredNorm();
  }
  return {std::sqrt(el / xl), std::sqrt(eg / xg)};
}

TEST(TestSurfaceSph, LeastSquaresConvergesAtSecondOrderOnASphereAndATorus) {
  // Halving the spacing: second order quarters the error (a ratio > 3.5 is an order > 1.8).
  const auto [l4, g4] = laplacianAndGradientErrors<3>(testing::sphereSample(1.0, 4000, 0.0, 1),
                                                      SurfaceOperator::kLeastSquares);
  const auto [l16, g16] = laplacianAndGradientErrors<3>(testing::sphereSample(1.0, 16000, 0.0, 1),
                                                        SurfaceOperator::kLeastSquares);
  EXPECT_GT(l4 / l16, 3.5);
  EXPECT_GT(g4 / g16, 3.5);
  EXPECT_LT(l16, 1e-3);
  const auto [tl1, tg1] = laplacianAndGradientErrors<3>(
      testing::torusSample(1.0, 0.4, 0.06, 0.0, 1), SurfaceOperator::kLeastSquares);
  const auto [tl2, tg2] = laplacianAndGradientErrors<3>(
      testing::torusSample(1.0, 0.4, 0.03, 0.0, 1), SurfaceOperator::kLeastSquares);
  EXPECT_GT(tl1 / tl2, 3.5);
  EXPECT_GT(tg1 / tg2, 3.5);
}

TEST(TestSurfaceSph, LeastSquaresConvergesOnDisorderedPointsWhereTheBrookshawLaplacianDoesNot) {
  // Half a spacing of jitter: the fit's Laplacian still converges (at first order or better);
  // the paper's Brookshaw sum grows as the spacing shrinks (an error ∝ disorder / h).
  const auto coarse = testing::sphereSample(1.0, 4000, 0.5, 2);
  const auto fine = testing::sphereSample(1.0, 16000, 0.5, 2);
  const double ls_coarse =
      laplacianAndGradientErrors<3>(coarse, SurfaceOperator::kLeastSquares).first;
  const double ls_fine = laplacianAndGradientErrors<3>(fine, SurfaceOperator::kLeastSquares).first;
  EXPECT_GT(ls_coarse / ls_fine, 1.8);
  const double sph_coarse = laplacianAndGradientErrors<3>(coarse, SurfaceOperator::kSph).first;
  const double sph_fine = laplacianAndGradientErrors<3>(fine, SurfaceOperator::kSph).first;
  EXPECT_GT(sph_fine, sph_coarse);
}

TEST(TestSurfaceSph, ACircleInTwoDimensions) {
  const auto coarse = testing::circleSample(1.0, 128, 0.0, 1);
  const auto fine = testing::circleSample(1.0, 256, 0.0, 1);
  const auto [l1, g1] = laplacianAndGradientErrors<2>(coarse, SurfaceOperator::kLeastSquares);
  const auto [l2, g2] = laplacianAndGradientErrors<2>(fine, SurfaceOperator::kLeastSquares);
  EXPECT_GT(l1 / l2, 3.5);
  EXPECT_GT(g1 / g2, 3.5);
  EXPECT_LT(l2, 1e-3);
}

TEST(TestSurfaceSph, TheAreasSumToTheSurfaceArea) {
  const auto sphere = testing::sphereSample(1.0, 16000, 0.0, 1);
  const SurfaceSph<3> sph(sphere.position, sphere.normal, 3.0 * sphere.spacing,
                          SurfaceOperator::kSph);
  double area = 0.0;
  for (double a : sph.area()) area += a;
  EXPECT_NEAR(area / (4.0 * kPi), 1.0, 0.01);
  EXPECT_GT(sph.meanNeighbours(), 20.0);
}

TEST(TestSurfaceSph, RejectsMismatchedNormalsAndAZeroSupport) {
  const std::vector<Vec<3>> x(3, Vec<3>::Zero()), n(2, Vec<3>::UnitZ());
  EXPECT_THROW(SurfaceSph<3>(x, n, 0.1, SurfaceOperator::kSph), std::invalid_argument);
  const std::vector<Vec<3>> n3(3, Vec<3>::UnitZ());
  EXPECT_THROW(SurfaceSph<3>(x, n3, 0.0, SurfaceOperator::kSph), std::invalid_argument);
}

}  // namespace
}  // namespace bubblesim
