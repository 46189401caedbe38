#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <utility>
#include <vector>

#include "core/regions/mode_shape_distance.h"
#include "core/regions/shape_sdf.h"

namespace bubblesim {
namespace {

Shape sphere(Point c, double r) {
  Shape s;
  s.kind = Shape::Kind::kSphere;
  s.center = c;
  s.radius = r;
  return s;
}

Shape box(Point lo, Point hi) {
  Shape s;
  s.kind = Shape::Kind::kBox;
  s.min = lo;
  s.max = hi;
  return s;
}

constexpr double kPi = 3.14159265358979323846;

Shape ellipsoid(Point c, Point semi) {
  Shape s;
  s.kind = Shape::Kind::kEllipsoid;
  s.center = c;
  s.semi_axes = semi;
  return s;
}

Shape modeSphere(Point c, double r, int n, double eps, Point axis) {
  Shape s = sphere(c, r);
  s.mode_n = n;
  s.mode_amplitude = eps;
  s.mode_axis = axis;
  return s;
}

// The distance from x to the nearest of `count` points of a closed curve c(t), t in [0, 2π).
template <class Curve>
double bruteForceDistance(const Vec<2>& x, Curve curve, int count) {
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < count; ++i) best = std::min(best, (x - curve(2 * kPi * i / count)).norm());
  return best;
}

// Points spread over the shape's box grown by 0.1, the centre and the axes included.
std::vector<Vec<2>> probes2D(int count) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.45, 0.45);
  std::vector<Vec<2>> points{Vec<2>(0, 0), Vec<2>(0.1, 0), Vec<2>(0, 0.05), Vec<2>(0.4, 0)};
  while (static_cast<int>(points.size()) < count) points.emplace_back(u(rng), u(rng));
  return points;
}

}  // namespace

// A dense sample of the curve bounds the true distance from above and, with spacing h, from
// below by d − h/2: the computed distance lies in [d_sampled − h, d_sampled] and has the sign
// of the inside test.
TEST(TestShapeSdf, EllipseDistanceMatchesADenseSampleOfTheCurve) {
  const double a = 0.3, b = 0.12;
  const Shape e = ellipsoid({0, 0, 0}, {a, b, 0});
  const int count = 400000;
  const double h = 2 * kPi * a / count;
  for (const Vec<2>& x : probes2D(60)) {
    const double d = signedDistance<2>(e, x);
    const double sampled = bruteForceDistance(
        x, [&](double t) { return Vec<2>(a * std::cos(t), b * std::sin(t)); }, count);
    EXPECT_LE(std::abs(d), sampled + 1e-12) << x.transpose();
    EXPECT_GE(std::abs(d), sampled - h) << x.transpose();
    EXPECT_EQ(d < 0, std::pow(x[0] / a, 2) + std::pow(x[1] / b, 2) < 1) << x.transpose();
  }
}

TEST(TestShapeSdf, EllipsoidWithEqualAxesIsASphereAndRotationTurnsIt) {
  const Shape round = ellipsoid({0.5, 0.5, 0.5}, {0.2, 0.2, 0.2});
  const Shape ball = sphere({0.5, 0.5, 0.5}, 0.2);
  for (const Vec<3>& x : {Vec<3>(0.5, 0.5, 0.5), Vec<3>(0.6, 0.5, 0.55), Vec<3>(0.9, 0.1, 0.2)})
    EXPECT_NEAR(signedDistance<3>(round, x), signedDistance<3>(ball, x), 1e-14);
  // Turned by 90° about z, semi-axes (0.3, 0.1) reach 0.1 along x and 0.3 along y.
  Shape turned = ellipsoid({0, 0, 0}, {0.3, 0.1, 0});
  turned.axes = {{{0, 1, 0}, {-1, 0, 0}, {0, 0, 1}}};
  const Shape swapped = ellipsoid({0, 0, 0}, {0.1, 0.3, 0});
  for (const Vec<2>& x : probes2D(20))
    EXPECT_NEAR(signedDistance<2>(turned, x), signedDistance<2>(swapped, x), 1e-14);
  const Box<2> box = boundingBox<2>(turned);
  EXPECT_NEAR(box.hi[0], 0.1, 1e-15);
  EXPECT_NEAR(box.hi[1], 0.3, 1e-15);
}

// Three distinct semi-axes: the distance is attained (a surface point at that distance) and no
// point of a fine parametric sample of the surface is closer.
TEST(TestShapeSdf, EllipsoidDistanceIsAttainedAndMinimal) {
  const Vec<3> e(0.3, 0.2, 0.1);
  const Shape s = ellipsoid({0, 0, 0}, {e[0], e[1], e[2]});
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.4, 0.4);
  const int count = 700;
  for (int k = 0; k < 25; ++k) {
    const Vec<3> x = k == 0 ? Vec<3>(0.05, 0.0, 0.0) : Vec<3>(u(rng), u(rng), u(rng));
    const double d = std::abs(signedDistance<3>(s, x));
    double sampled = std::numeric_limits<double>::infinity();
    for (int i = 0; i <= count; ++i)
      for (int j = 0; j < 2 * count; ++j) {
        const double th = kPi * i / count, ph = kPi * j / count;
        const Vec<3> p(e[0] * std::sin(th) * std::cos(ph), e[1] * std::sin(th) * std::sin(ph),
                       e[2] * std::cos(th));
        sampled = std::min(sampled, (x - p).norm());
      }
    EXPECT_LE(d, sampled + 1e-12) << x.transpose();
    EXPECT_GE(d, sampled - 2e-3) << x.transpose();  // the sample's spacing is ≤ π·0.3/700
  }
}

TEST(TestShapeSdf, ModeShapeDistanceMatchesADenseSampleOfTheCurve) {
  // The scene format's extremes included: n up to 64, |ε| up to 0.5.
  for (const auto& [n, eps] : {std::pair{2, 0.05}, std::pair{3, -0.2}, std::pair{8, 0.02},
                               std::pair{2, 0.5}, std::pair{64, 0.01}, std::pair{64, -0.5}}) {
    const double r = 0.25;
    const ShapeMode mode{r, n, eps};
    const Shape s = modeSphere({0, 0, 0}, r, n, eps, {0, 1, 0});  // θ from +y
    const int count = 400000;
    const double h = 2 * kPi * r * (1 + std::abs(eps)) / count;
    for (const Vec<2>& x : probes2D(60)) {
      const double d = signedDistance<2>(s, x);
      const double sampled = bruteForceDistance(
          x,
          [&](double t) {
            const double rt = modeRadius<2>(mode, t);
            return Vec<2>(-rt * std::sin(t), rt * std::cos(t));  // t from +y, counter-clockwise
          },
          count);
      EXPECT_LE(std::abs(d), sampled + 1e-12) << n << " " << x.transpose();
      EXPECT_GE(std::abs(d), sampled - h) << n << " " << x.transpose();
      const double theta = std::atan2(-x[0], x[1]);
      EXPECT_EQ(d < 0, x.norm() < modeRadius<2>(mode, theta)) << n << " " << x.transpose();
    }
  }
}

// In 3D the surface of revolution about the axis: its distance is the meridian curve's, and
// P_2 = (3 cos²θ − 1)/2 puts the poles at R(1 + ε) and the equator at R(1 − ε/2).
TEST(TestShapeSdf, ModeSphereIsASurfaceOfRevolutionWithLegendreProfile) {
  const double r = 0.25, eps = 0.1;
  const Shape s = modeSphere({0.5, 0.5, 0.5}, r, 2, eps, {0, 0, 1});
  EXPECT_NEAR(signedDistance<3>(s, Vec<3>(0.5, 0.5, 0.5 + r * (1 + eps))), 0.0, 1e-14);
  EXPECT_NEAR(signedDistance<3>(s, Vec<3>(0.5 + r * (1 - eps / 2), 0.5, 0.5)), 0.0, 1e-14);
  const Vec<3> p(0.62, 0.58, 0.71), q(0.5 + std::hypot(0.12, 0.08), 0.5, 0.71);  // same meridian
  EXPECT_NEAR(signedDistance<3>(s, p), signedDistance<3>(s, q), 1e-14);
  EXPECT_NEAR(legendre(2, 0.3), 0.5 * (3 * 0.09 - 1), 1e-15);
  EXPECT_NEAR(legendre(3, 0.3), 0.5 * (5 * 0.027 - 3 * 0.3), 1e-15);
  const Shape plain = sphere({0.5, 0.5, 0.5}, r);
  const Shape flat = modeSphere({0.5, 0.5, 0.5}, r, 4, 0.0, {1, 0, 0});
  EXPECT_NEAR(signedDistance<3>(flat, p), signedDistance<3>(plain, p), 1e-13);
  const Box<3> box = boundingBox<3>(s);
  EXPECT_NEAR(box.hi[2], 0.5 + r * (1 + eps), 1e-15);
}

TEST(TestShapeSdf, SphereIsExact) {
  const Shape s = sphere({0.5, 0.5, 0.5}, 0.25);
  EXPECT_NEAR(signedDistance<3>(s, Vec<3>(0.5, 0.5, 0.5)), -0.25, 1e-15);
  EXPECT_NEAR(signedDistance<3>(s, Vec<3>(1.0, 0.5, 0.5)), 0.25, 1e-15);
  EXPECT_NEAR(signedDistance<2>(s, Vec<2>(0.5, 0.85)), 0.1, 1e-15);
}

TEST(TestShapeSdf, BoxIsExactInsideOutsideAndAtCorners) {
  const Shape b = box({0, 0, 0}, {2, 1, 0});
  EXPECT_NEAR(signedDistance<2>(b, Vec<2>(1.0, 0.5)), -0.5, 1e-15);
  EXPECT_NEAR(signedDistance<2>(b, Vec<2>(0.2, 0.5)), -0.2, 1e-15);
  EXPECT_NEAR(signedDistance<2>(b, Vec<2>(3.0, 0.5)), 1.0, 1e-15);
  EXPECT_NEAR(signedDistance<2>(b, Vec<2>(3.0, 2.0)), std::sqrt(2.0), 1e-15);
}

TEST(TestShapeSdf, HalfSpaceRegionLiesAgainstTheNormal) {
  Shape h;
  h.kind = Shape::Kind::kHalfSpace;
  h.point = {0, 1, 0};
  h.normal = {0, 1, 0};
  EXPECT_NEAR(signedDistance<3>(h, Vec<3>(5, 0.25, -2)), -0.75, 1e-15);
  EXPECT_NEAR(signedDistance<3>(h, Vec<3>(5, 1.5, -2)), 0.5, 1e-15);
  const Box<3> b = boundingBox<3>(h);
  EXPECT_EQ(b.hi[1], 1.0);
  EXPECT_TRUE(std::isinf(b.lo[1]));
  EXPECT_TRUE(std::isinf(b.hi[0]));
}

TEST(TestShapeSdf, UnionAndDifferenceCombineSigns) {
  Shape u;
  u.kind = Shape::Kind::kUnion;
  u.children = {sphere({0, 0, 0}, 1), sphere({3, 0, 0}, 1)};
  EXPECT_NEAR(signedDistance<2>(u, Vec<2>(1.5, 0)), 0.5, 1e-15);
  EXPECT_NEAR(signedDistance<2>(u, Vec<2>(3, 0)), -1.0, 1e-15);
  Shape d;
  d.kind = Shape::Kind::kDifference;
  d.children = {box({-2, -2, 0}, {2, 2, 0}), sphere({0, 0, 0}, 1)};
  EXPECT_NEAR(signedDistance<2>(d, Vec<2>(0, 0)), 1.0, 1e-15);     // in the hole
  EXPECT_NEAR(signedDistance<2>(d, Vec<2>(1.5, 0)), -0.5, 1e-15);  // in the wall
  const Box<2> bb = boundingBox<2>(d);
  EXPECT_EQ(bb.lo[0], -2.0);
  EXPECT_EQ(bb.hi[1], 2.0);
}

// An intersection is where all its shapes are (max of the distances), and its box the overlap
// of theirs: a unit disc cut by the half-plane x <= 0.5 and a box, [-1, 0.5] x [-0.5, 0.5].
TEST(TestShapeSdf, IntersectionTakesTheOverlapAndItsBox) {
  Shape cut;
  cut.kind = Shape::Kind::kHalfSpace;
  cut.point = {0.5, 0, 0};
  cut.normal = {1, 0, 0};
  Shape i;
  i.kind = Shape::Kind::kIntersection;
  i.children = {sphere({0, 0, 0}, 1), cut, box({-2, -0.5, 0}, {2, 0.5, 0})};
  EXPECT_NEAR(signedDistance<2>(i, Vec<2>(0, 0)), -0.5, 1e-15);     // the box's faces are nearest
  EXPECT_NEAR(signedDistance<2>(i, Vec<2>(0.75, 0)), 0.25, 1e-15);  // past the cut
  EXPECT_NEAR(signedDistance<2>(i, Vec<2>(-0.9, 0)), -0.1, 1e-15);  // inside, near the disc
  const Box<2> bb = boundingBox<2>(i);
  EXPECT_EQ(bb.lo[0], -1.0);
  EXPECT_EQ(bb.hi[0], 0.5);
  EXPECT_EQ(bb.lo[1], -0.5);
  EXPECT_EQ(bb.hi[1], 0.5);
}

}  // namespace bubblesim
