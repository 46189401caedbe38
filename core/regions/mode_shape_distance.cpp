#include "core/regions/mode_shape_distance.h"
#include "core/grid/math_constants.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace bubblesim {
namespace {

// y in the plane of the curve: u along the axis, v across it (in 3D the meridian half-plane
// through y, v ≥ 0: the closest point of a surface of revolution lies in that plane).
template <int D>
void planeCoordinates(const Vec<D>& axis, const Vec<D>& y, double& u, double& v) {
  u = y.dot(axis);
  if constexpr (D == 2)
    v = y[1] * axis[0] - y[0] * axis[1];
  else
    v = (y - u * axis).norm();
}

// The squared distance from (u, v) to the curve point at parameter t. For t outside [0, π] in
// 3D it is the mirror point of the meridian, also on the surface (P_n(cos θ) is even in θ).
template <int D>
double squaredDistanceAt(const ShapeMode& mode, double u, double v, double t) {
  const double r = modeRadius<D>(mode, t);
  const double du = u - r * std::cos(t), dv = v - r * std::sin(t);
  return du * du + dv * dv;
}

// Golden-section search for the minimum of the squared distance on [a, b].
template <int D>
double minimumOnBracket(const ShapeMode& mode, double u, double v, double a, double b) {
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double c = b - g * (b - a), d = a + g * (b - a);
  double fc = squaredDistanceAt<D>(mode, u, v, c), fd = squaredDistanceAt<D>(mode, u, v, d);
  for (int it = 0; it < 90; ++it) {
    if (fc < fd) {
      b = d;
      d = c;
      fd = fc;
      c = b - g * (b - a);
      fc = squaredDistanceAt<D>(mode, u, v, c);
    } else {
      a = c;
      c = d;
      fc = fd;
      d = a + g * (b - a);
      fd = squaredDistanceAt<D>(mode, u, v, d);
    }
  }
  return std::min(fc, fd);
}

}  // namespace

double legendre(int n, double x) {
  double previous = 1.0, current = x;
  if (n == 0) return previous;
  for (int k = 1; k < n; ++k) {
    const double next = ((2 * k + 1) * x * current - k * previous) / (k + 1);
    previous = current;
    current = next;
  }
  return current;
}

template <int D>
double modeRadius(const ShapeMode& mode, double theta) {
  const double shape = D == 2 ? std::cos(mode.n * theta) : legendre(mode.n, std::cos(theta));
  return mode.radius * (1.0 + mode.amplitude * shape);
}

// The radial gap g = ρ − r(θ_y) gives the sign (the curve is star-shaped about the centre for
// |ε| < 1) and a point of the curve at distance |g|, so the closest point lies in the disc of
// radius |g| about y, that is within asin(|g|/ρ) of θ_y. That window is sampled densely enough
// to separate the n lobes, and every sampled local minimum is refined by golden section: the
// squared distance is found to rounding, hence the distance too.
template <int D>
double modeShapeSignedDistance(const ShapeMode& mode, const Vec<D>& axis, const Vec<D>& y) {
  double u = 0.0, v = 0.0;
  planeCoordinates<D>(axis, y, u, v);
  const double rho = std::hypot(u, v), theta = std::atan2(v, u);
  const double gap = rho - modeRadius<D>(mode, theta);
  const double reach = std::abs(gap) < rho ? std::asin(std::abs(gap) / rho) : kPi;
  const double half_window = std::min(kPi, 1.01 * reach + 1e-9);
  const int samples = 2 * (32 + 8 * mode.n) + 1;  // odd: θ_y itself is one
  const double step = 2.0 * half_window / (samples - 1);
  std::vector<double> f(static_cast<std::size_t>(samples));
  for (int i = 0; i < samples; ++i)
    f[static_cast<std::size_t>(i)] =
        squaredDistanceAt<D>(mode, u, v, theta - half_window + i * step);
  double best = gap * gap;
  for (int i = 0; i < samples; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    const bool below_left = i == 0 || f[k] <= f[k - 1];
    const bool below_right = i == samples - 1 || f[k] <= f[k + 1];
    if (!below_left || !below_right) continue;
    const double t = theta - half_window + i * step;
    best = std::min(best, minimumOnBracket<D>(mode, u, v, t - step, t + step));
  }
  const double distance = std::sqrt(best);
  return gap < 0.0 ? -distance : distance;
}

template double modeRadius<2>(const ShapeMode&, double);
template double modeRadius<3>(const ShapeMode&, double);
template double modeShapeSignedDistance<2>(const ShapeMode&, const Vec<2>&, const Vec<2>&);
template double modeShapeSignedDistance<3>(const ShapeMode&, const Vec<3>&, const Vec<3>&);

}  // namespace bubblesim
