// \brief Points on analytic surfaces with their normals, the curvature sum ∇·n and the exact
// surface operators of an ambient function f: for the SPH surface operators' tests and their
// convergence study (tools/study_surface_operators.cpp). Quasi-uniform samplings (a circle's
// equal arcs, the Fibonacci sphere, a torus in rings of equal arc) with an optional seeded
// tangential jitter, a fraction of the spacing.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <vector>

#include "core/grid/grid.h"
#include "core/grid/math_constants.h"

namespace bubblesim::testing {

template <int D>
struct SurfaceSample {
  std::vector<Vec<D>> position, normal;
  std::vector<double> curvature;  // ∇·n (2/R on a sphere)
  double spacing = 0.0;           // mean distance between neighbours
};

// A circle of radius r about the origin, n points.
inline SurfaceSample<2> circleSample(double r, int n, double jitter, unsigned seed) {
  SurfaceSample<2> s;
  s.spacing = 2.0 * kPi * r / n;
  std::mt19937 draw(seed);
  std::uniform_real_distribution<double> shift(-0.5 * jitter, 0.5 * jitter);
  for (int k = 0; k < n; ++k) {
    const double t = 2.0 * kPi * (k + shift(draw)) / n;
    const Vec<2> normal(std::cos(t), std::sin(t));
    s.position.push_back(r * normal);
    s.normal.push_back(normal);
    s.curvature.push_back(1.0 / r);
  }
  return s;
}

// A sphere of radius r about the origin: the Fibonacci lattice of n points.
inline SurfaceSample<3> sphereSample(double r, int n, double jitter, unsigned seed) {
  SurfaceSample<3> s;
  s.spacing = std::sqrt(4.0 * kPi / n) * r;
  std::mt19937 draw(seed);
  std::uniform_real_distribution<double> shift(-0.5 * jitter, 0.5 * jitter);
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  for (int k = 0; k < n; ++k) {
    const double z = 1.0 - (2.0 * k + 1.0) / n, rho = std::sqrt(1.0 - z * z);
    Vec<3> normal(rho * std::cos(golden * k), rho * std::sin(golden * k), z);
    if (jitter > 0.0) {
      // A tangential step of up to jitter/2 spacings in each tangent direction.
      Vec<3> e1 = normal.cross(std::abs(normal[0]) < 0.9 ? Vec<3>::UnitX() : Vec<3>::UnitY());
      e1.normalize();
      const Vec<3> e2 = normal.cross(e1);
      normal = (normal + s.spacing / r * (shift(draw) * e1 + shift(draw) * e2)).normalized();
    }
    s.position.push_back(r * normal);
    s.normal.push_back(normal);
    s.curvature.push_back(2.0 / r);
  }
  return s;
}

// A torus about the z axis (tube radius a around a circle of radius big_r > a), in rings of
// equal arc at spacing ≈ `spacing` along the tube and around it; each ring turned by the
// golden angle against the last.
inline SurfaceSample<3> torusSample(double big_r, double a, double spacing, double jitter,
                                    unsigned seed) {
  SurfaceSample<3> s;
  s.spacing = spacing;
  std::mt19937 draw(seed);
  std::uniform_real_distribution<double> shift(-0.5 * jitter, 0.5 * jitter);
  const int rings = static_cast<int>(std::lround(2.0 * kPi * a / spacing));
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < rings; ++i) {
    const double theta0 = 2.0 * kPi * i / rings;
    const double arm0 = big_r + a * std::cos(theta0);
    const int around = static_cast<int>(std::lround(2.0 * kPi * arm0 / spacing));
    for (int k = 0; k < around; ++k) {
      const double theta = theta0 + shift(draw) * spacing / a;
      const double arm = big_r + a * std::cos(theta);
      const double phi = golden * i + 2.0 * kPi * k / around + shift(draw) * spacing / arm;
      const Vec<3> normal(std::cos(theta) * std::cos(phi), std::cos(theta) * std::sin(phi),
                          std::sin(theta));
      s.position.push_back(Vec<3>(arm * std::cos(phi), arm * std::sin(phi), a * std::sin(theta)));
      s.normal.push_back(normal);
      s.curvature.push_back(1.0 / a + std::cos(theta) / arm);
    }
  }
  return s;
}

// f(x) = x_0 x_{D-1} + x_1 + x_0²/2: its value, gradient and Hessian, and from them the exact
// surface gradient P∇f and Laplace–Beltrami Δf − nᵀ(∇∇f)n − (∇·n)(n·∇f).
template <int D>
struct TestFunction {
  static double value(const Vec<D>& x) { return x[0] * x[D - 1] + x[1] + 0.5 * x[0] * x[0]; }
  static Vec<D> gradient(const Vec<D>& x) {
    Vec<D> g = Vec<D>::Zero();
    g[0] += x[D - 1] + x[0];
    g[D - 1] += x[0];
    g[1] += 1.0;
    return g;
  }
  static Eigen::Matrix<double, D, D> hessian() {
    Eigen::Matrix<double, D, D> h = Eigen::Matrix<double, D, D>::Zero();
    h(0, D - 1) += 1.0;
    h(D - 1, 0) += 1.0;
    h(0, 0) += 1.0;
    return h;
  }
  static Vec<D> surfaceGradient(const Vec<D>& x, const Vec<D>& n) {
    const Vec<D> g = gradient(x);
    return g - n.dot(g) * n;
  }
  static double laplaceBeltrami(const Vec<D>& x, const Vec<D>& n, double curvature) {
    const Eigen::Matrix<double, D, D> h = hessian();
    return h.trace() - n.dot(h * n) - curvature * n.dot(gradient(x));
  }
};

}  // namespace bubblesim::testing
