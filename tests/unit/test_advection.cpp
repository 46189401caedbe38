// CPU advection (cpu/flow/advection.h): semi-Lagrangian and MacCormack (Selle et al. 2008) on
// the MAC grid, 2D and 3D. Exactness on uniform and linear fields, convergence orders of a
// solid-body rotation of a smooth bump over one revolution, the MacCormack clamp on a step,
// interpolation and argument checks.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <random>
#include <stdexcept>
#include <vector>

#include "core/flow/flow_views.h"
#include "cpu/flow/advection.h"

namespace bubblesim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr AdvectionScheme kSchemes[] = {AdvectionScheme::kSemiLagrangian,
                                        AdvectionScheme::kMacCormack};

const char* name(AdvectionScheme scheme) {
  return scheme == AdvectionScheme::kMacCormack ? "MacCormack" : "semi-Lagrangian";
}

using Point = std::array<double, 3>;
using PointFunction = std::function<double(const Point&)>;

GridShape makeShape(int dim, int n, double dx, const Point& origin = {0.0, 0.0, 0.0}) {
  GridShape shape;
  shape.dim = dim;
  shape.n[0] = n;
  shape.n[1] = n;
  shape.n[2] = dim == 3 ? n : 1;
  shape.dx = dx;
  for (int d = 0; d < 3; ++d) shape.origin[d] = origin[d];
  return shape;
}

// Lattice point (i,j,k) of the faces normal to `axis` (axis < 0: cell centres).
struct LatticeIndex {
  int size[3];
  Point centre(const GridShape& shape, int axis, int i, int j, int k) const {
    Point x;
    const int index[3] = {i, j, k};
    for (int d = 0; d < 3; ++d)
      x[d] = shape.origin[d] + (index[d] + (d == axis ? 0.0 : 0.5)) * shape.dx;
    return x;
  }
};

LatticeIndex latticeOf(const GridShape& shape, int axis) {
  LatticeIndex l{{shape.n[0], shape.n[1], shape.n[2]}};
  if (axis >= 0) l.size[axis] += 1;
  return l;
}

// Calls visit(linear index, centre, lattice index) for every point of a lattice.
template <class Visit>
void forEachPoint(const GridShape& shape, int axis, const Visit& visit) {
  const LatticeIndex l = latticeOf(shape, axis);
  std::size_t linear = 0;
  for (int k = 0; k < l.size[2]; ++k)
    for (int j = 0; j < l.size[1]; ++j)
      for (int i = 0; i < l.size[0]; ++i, ++linear)
        visit(linear, l.centre(shape, axis, i, j, k), std::array<int, 3>{i, j, k});
}

struct MacArrays {
  GridShape shape;
  std::vector<float> u[3];

  explicit MacArrays(const GridShape& s) : shape(s) {
    for (int a = 0; a < s.dim; ++a) u[a].assign(s.faceCount(a), 0.0f);
  }
  MacArrays(const GridShape& s, const std::array<PointFunction, 3>& f) : MacArrays(s) {
    for (int a = 0; a < s.dim; ++a)
      forEachPoint(s, a, [&](std::size_t n, const Point& x, const std::array<int, 3>&) {
        u[a][n] = static_cast<float>(f[a](x));
      });
  }
  ConstMacView view() const {
    ConstMacView v;
    v.shape = shape;
    for (int a = 0; a < shape.dim; ++a) v.u[a] = u[a].data();
    return v;
  }
  MacView mutableView() {
    MacView v;
    v.shape = shape;
    for (int a = 0; a < shape.dim; ++a) v.u[a] = u[a].data();
    return v;
  }
};

std::vector<float> cellField(const GridShape& shape, const PointFunction& f) {
  std::vector<float> phi(shape.cellCount());
  forEachPoint(shape, -1, [&](std::size_t n, const Point& x, const std::array<int, 3>&) {
    phi[n] = static_cast<float>(f(x));
  });
  return phi;
}

// True when lattice index `index` is at least `margin` points from every wall of the lattice.
bool inInterior(const GridShape& shape, int axis, const std::array<int, 3>& index, int margin) {
  const LatticeIndex l = latticeOf(shape, axis);
  for (int d = 0; d < shape.dim; ++d)
    if (index[d] < margin || index[d] >= l.size[d] - margin) return false;
  return true;
}

// ---- interpolation -------------------------------------------------------------------------

TEST(AdvectionSampling, ReproducesLinearFieldsAndClampsToTheBox) {
  for (int dim : {2, 3}) {
    const GridShape shape = makeShape(dim, 9, 0.25, {-1.0, 0.5, 2.0});
    const auto ux = [](const Point& x) { return 0.5 + 1.5 * x[0] - 0.25 * x[1] + 0.75 * x[2]; };
    const auto uy = [](const Point& x) { return -1.0 + 0.5 * x[0] + 2.0 * x[1] - 1.0 * x[2]; };
    const auto uz = [](const Point& x) { return 0.25 - 0.5 * x[0] + 0.125 * x[1] + x[2]; };
    const MacArrays field(shape, {ux, uy, uz});

    // In 2D the lattices sit in the plane z = origin + dx/2, which the samples ignore.
    const auto inPlane = [&](Point x) {
      if (dim == 2) x[2] = shape.origin[2] + 0.5 * shape.dx;
      return x;
    };
    // Exact (to float storage) anywhere a full stencil exists: half a cell inside the box.
    for (const Point& sample :
         {Point{-0.8, 0.8, 2.3}, Point{0.17, 1.93, 3.61}, Point{0.9, 2.3, 2.4}}) {
      const Point x = inPlane(sample);
      const Point u = cpu::sampleVelocity(field.view(), sample);
      EXPECT_NEAR(u[0], ux(x), 1e-5) << "dim " << dim;
      EXPECT_NEAR(u[1], uy(x), 1e-5) << "dim " << dim;
      EXPECT_NEAR(u[2], dim == 3 ? uz(x) : 0.0, 1e-5) << "dim " << dim;
      EXPECT_EQ(cpu::sampleVelocityComponent(field.view(), 1, x), u[1]);
    }
    // A face centre returns its stored component exactly.
    forEachPoint(shape, 0, [&](std::size_t n, const Point& x, const std::array<int, 3>&) {
      ASSERT_EQ(cpu::sampleVelocityComponent(field.view(), 0, x), field.u[0][n]);
    });
    // Outside the box: the value at the clamped point.
    const Point outside{-3.0, 9.0, 2.6};
    const Point clamped{-1.0, 0.5 + 9 * 0.25, 2.6};
    const Point u_out = cpu::sampleVelocity(field.view(), outside);
    const Point u_in = cpu::sampleVelocity(field.view(), clamped);
    for (int d = 0; d < 3; ++d) EXPECT_EQ(u_out[d], u_in[d]);

    const auto phi_f = [](const Point& x) { return 3.0 - x[0] + 0.5 * x[1] + 2.0 * x[2]; };
    const std::vector<float> phi = cellField(shape, phi_f);
    const Point x{0.0, 1.1, 3.0};
    EXPECT_NEAR(cpu::sampleCellScalar(shape, phi.data(), x), phi_f(inPlane(x)), 1e-5);
  }
}

// ---- exactness -----------------------------------------------------------------------------

TEST(AdvectionExactness, UniformVelocityIsPreservedExactly) {
  for (int dim : {2, 3}) {
    const GridShape shape = makeShape(dim, 11, 0.1, {0.3, -0.2, 0.1});
    const double dt = 0.2;  // 1.4, -0.8, 0.6 cells per step
    const MacArrays in(shape, {[](const Point&) { return 0.7; }, [](const Point&) { return -0.4; },
                               [](const Point&) { return 0.3; }});
    const std::vector<float> constant(shape.cellCount(), 2.5f);
    for (AdvectionScheme scheme : kSchemes) {
      MacArrays out(shape);
      cpu::advectVelocity(in.view(), out.mutableView(), dt, scheme);
      for (int a = 0; a < dim; ++a) EXPECT_EQ(out.u[a], in.u[a]) << name(scheme) << " axis " << a;
      std::vector<float> phi(shape.cellCount());
      cpu::advectCellScalar(in.view(), shape, constant.data(), phi.data(), dt, scheme);
      EXPECT_EQ(phi, constant) << name(scheme);
    }
  }
}

// A linear scalar in a constant velocity is shifted by u*dt (1.6, -1.0, 0.6 cells) wherever
// the departure stencils stay inside the box.
TEST(AdvectionExactness, LinearScalarIsShiftedExactly) {
  for (int dim : {2, 3}) {
    const GridShape shape = makeShape(dim, 14, 0.05, {1.0, 2.0, -1.0});
    const double dt = 0.1;
    const Point u = {0.8, -0.5, dim == 3 ? 0.3 : 0.0};
    const MacArrays vel(shape,
                        {[&](const Point&) { return u[0]; }, [&](const Point&) { return u[1]; },
                         [&](const Point&) { return u[2]; }});
    const auto phi_f = [&](const Point& x) {
      return 0.3 + 1.7 * x[0] - 0.9 * x[1] + (dim == 3 ? 0.4 * x[2] : 0.0);
    };
    const std::vector<float> phi = cellField(shape, phi_f);
    for (AdvectionScheme scheme : kSchemes) {
      std::vector<float> out(phi.size());
      cpu::advectCellScalar(vel.view(), shape, phi.data(), out.data(), dt, scheme);
      int checked = 0;
      forEachPoint(shape, -1, [&](std::size_t n, const Point& x, const std::array<int, 3>& c) {
        if (!inInterior(shape, -1, c, 4)) return;
        const Point departure = {x[0] - u[0] * dt, x[1] - u[1] * dt, x[2] - u[2] * dt};
        EXPECT_NEAR(out[n], phi_f(departure), 2e-6 * 5.0) << name(scheme) << " dim " << dim;
        ++checked;
      });
      EXPECT_GT(checked, 0);
    }
  }
}

// u = (c, s x, r y) is carried exactly: u_x stays c, u_y(x) = s (x - c dt) and
// u_z(x) = r (y - s dt (x - c dt / 2)), the exact departure along the parabolic path that the
// midpoint rule integrates exactly.
TEST(AdvectionExactness, LinearVelocityIsShiftedExactly) {
  constexpr double c = 0.9, s = 1.3, r = -0.7;
  for (int dim : {2, 3}) {
    const GridShape shape = makeShape(dim, 16, 0.1, {-0.4, 0.2, 0.0});
    const double dt = 0.15;  // up to 1.4 cells per step along x, 1.2 along y
    const MacArrays in(shape,
                       {[](const Point&) { return c; }, [](const Point& x) { return s * x[0]; },
                        [](const Point& x) { return r * x[1]; }});
    for (AdvectionScheme scheme : kSchemes) {
      MacArrays out(shape);
      cpu::advectVelocity(in.view(), out.mutableView(), dt, scheme);
      for (int a = 0; a < dim; ++a) {
        int checked = 0;
        forEachPoint(shape, a, [&](std::size_t n, const Point& x, const std::array<int, 3>& f) {
          if (!inInterior(shape, a, f, 4)) return;
          const double expected = a == 0   ? c
                                  : a == 1 ? s * (x[0] - c * dt)
                                           : r * (x[1] - s * dt * (x[0] - 0.5 * c * dt));
          EXPECT_NEAR(out.u[a][n], expected, 1e-5)
              << name(scheme) << " dim " << dim << " axis " << a;
          ++checked;
        });
        EXPECT_GT(checked, 0);
      }
    }
  }
}

// ---- convergence: solid-body rotation of a Gaussian bump, one revolution -------------------

// Domain [0,1]^dim, angular velocity 2 pi about the centre (about the z axis in 2D, the
// (1,1,1) diagonal in 3D); n steps per revolution (1.3 cells per step at the bump). The bump
// (sigma 0.08 in 2D, 0.1 in 3D) sits 0.2 from the axis. Returns the L1 error relative to the
// L1 norm of the bump after one revolution, when it should be back where it started.
double rotationError(int dim, int n, double sigma, AdvectionScheme scheme) {
  const GridShape shape = makeShape(dim, n, 1.0 / n);
  const double omega = 2.0 * kPi;
  const double k = dim == 3 ? 1.0 / std::sqrt(3.0) : 0.0;
  const Point axis = {k, k, dim == 3 ? k : 1.0};
  const auto rotation = [&](int component) {
    return [=](const Point& x) {
      const Point q = {x[0] - 0.5, x[1] - 0.5, dim == 3 ? x[2] - 0.5 : 0.0};
      const Point w_cross_q = {axis[1] * q[2] - axis[2] * q[1], axis[2] * q[0] - axis[0] * q[2],
                               axis[0] * q[1] - axis[1] * q[0]};
      return omega * w_cross_q[component];
    };
  };
  const MacArrays vel(shape, {rotation(0), rotation(1), rotation(2)});
  const double offset = 0.2 / std::sqrt(2.0);  // perpendicular to either axis
  const Point centre = dim == 3 ? Point{0.5 + offset, 0.5 - offset, 0.5} : Point{0.5, 0.7, 0.5};
  const std::vector<float> initial = cellField(shape, [&](const Point& x) {
    double r2 = 0.0;
    for (int d = 0; d < dim; ++d) r2 += (x[d] - centre[d]) * (x[d] - centre[d]);
    return std::exp(-r2 / (2.0 * sigma * sigma));
  });

  std::vector<float> phi = initial, next(initial.size());
  const double dt = 1.0 / n;
  for (int step = 0; step < n; ++step) {
    cpu::advectCellScalar(vel.view(), shape, phi.data(), next.data(), dt, scheme);
    phi.swap(next);
  }
  double error = 0.0, norm = 0.0;
  for (std::size_t i = 0; i < phi.size(); ++i) {
    error += std::abs(static_cast<double>(phi[i]) - initial[i]);
    norm += std::abs(static_cast<double>(initial[i]));
  }
  return error / norm;
}

struct ObservedOrders {
  double semi_lagrangian_error, mac_cormack_error;  // at the finer resolution
  double semi_lagrangian_order, mac_cormack_order;
};

ObservedOrders measureOrders(int dim, int coarse, double sigma) {
  const double sl_coarse = rotationError(dim, coarse, sigma, AdvectionScheme::kSemiLagrangian);
  const double sl_fine = rotationError(dim, 2 * coarse, sigma, AdvectionScheme::kSemiLagrangian);
  const double mc_coarse = rotationError(dim, coarse, sigma, AdvectionScheme::kMacCormack);
  const double mc_fine = rotationError(dim, 2 * coarse, sigma, AdvectionScheme::kMacCormack);
  const ObservedOrders o{sl_fine, mc_fine, std::log2(sl_coarse / sl_fine),
                         std::log2(mc_coarse / mc_fine)};
  std::printf(
      "  rotation %dD, n %d -> %d: semi-Lagrangian L1 %.4f -> %.4f (order %.2f), "
      "MacCormack L1 %.4f -> %.4f (order %.2f)\n",
      dim, coarse, 2 * coarse, sl_coarse, sl_fine, o.semi_lagrangian_order, mc_coarse, mc_fine,
      o.mac_cormack_order);
  return o;
}

// Measured (n 64 -> 128): semi-Lagrangian 0.87, MacCormack 1.90.
TEST(AdvectionConvergence, RotationOrders2D) {
  const ObservedOrders o = measureOrders(2, 64, 0.08);
  EXPECT_GE(o.semi_lagrangian_order, 0.8);
  EXPECT_LE(o.semi_lagrangian_order, 1.3);
  EXPECT_GE(o.mac_cormack_order, 1.75);
  EXPECT_LT(o.mac_cormack_error, 0.25 * o.semi_lagrangian_error);
}

// 3D is kept coarse for time (n 20 -> 40, still pre-asymptotic): measured semi-Lagrangian 0.78,
// MacCormack 1.45.
TEST(AdvectionConvergence, RotationOrders3D) {
  const ObservedOrders o = measureOrders(3, 20, 0.1);
  EXPECT_GE(o.semi_lagrangian_order, 0.65);
  EXPECT_LE(o.semi_lagrangian_order, 1.3);
  EXPECT_GE(o.mac_cormack_order, 1.3);
  EXPECT_GE(o.mac_cormack_order, o.semi_lagrangian_order + 0.5);
  EXPECT_LT(o.mac_cormack_error, 0.4 * o.semi_lagrangian_error);
}

// ---- the MacCormack clamp ------------------------------------------------------------------

// A step in a rotating flow: the unlimited combination phi^ + (phi - phi~)/2 overshoots, the
// scheme's clamped result never leaves the initial [0, 1].
TEST(AdvectionMacCormack, ClampKeepsAStepWithinItsInitialRange) {
  for (int dim : {2, 3}) {
    const int n = dim == 3 ? 20 : 48;
    const GridShape shape = makeShape(dim, n, 1.0 / n);
    const MacArrays vel(shape, {[](const Point& x) { return -2.0 * kPi * (x[1] - 0.5); },
                                [](const Point& x) { return 2.0 * kPi * (x[0] - 0.5) + 0.3; },
                                [](const Point&) { return 0.4; }});
    std::vector<float> phi = cellField(shape, [](const Point& x) {
      return std::abs(x[0] - 0.5) < 0.2 && std::abs(x[1] - 0.6) < 0.15 ? 1.0 : 0.0;
    });
    const double dt = 0.7 / n;
    bool unlimited_overshoots = false;
    std::vector<float> forward(phi.size()), backward(phi.size()), next(phi.size());
    for (int step = 0; step < 10; ++step) {
      cpu::advectCellScalar(vel.view(), shape, phi.data(), forward.data(), dt,
                            AdvectionScheme::kSemiLagrangian);
      cpu::advectCellScalar(vel.view(), shape, forward.data(), backward.data(), -dt,
                            AdvectionScheme::kSemiLagrangian);
      for (std::size_t i = 0; i < phi.size(); ++i) {
        const double unlimited = forward[i] + 0.5 * (phi[i] - backward[i]);
        unlimited_overshoots |= unlimited < -1e-3 || unlimited > 1.0 + 1e-3;
      }
      cpu::advectCellScalar(vel.view(), shape, phi.data(), next.data(), dt,
                            AdvectionScheme::kMacCormack);
      phi.swap(next);
      const auto [lo, hi] = std::minmax_element(phi.begin(), phi.end());
      ASSERT_GE(*lo, 0.0f) << "dim " << dim << " step " << step;
      ASSERT_LE(*hi, 1.0f) << "dim " << dim << " step " << step;
    }
    EXPECT_TRUE(unlimited_overshoots) << "the step should exercise the clamp, dim " << dim;
  }
}

// The same for velocity self-advection: a step in u_x stays within [0.5, 1.5].
TEST(AdvectionMacCormack, ClampKeepsAVelocityStepWithinItsInitialRange) {
  for (int dim : {2, 3}) {
    const int n = dim == 3 ? 16 : 40;
    const GridShape shape = makeShape(dim, n, 1.0 / n);
    MacArrays u(shape, {[](const Point& x) { return x[0] + 0.7 * x[1] < 0.8 ? 1.5 : 0.5; },
                        [](const Point& x) { return x[0] < 0.5 ? 0.3 : -0.2; },
                        [](const Point&) { return 0.25; }});
    const double dt = 0.9 / n;
    for (int step = 0; step < 8; ++step) {
      MacArrays next(shape);
      cpu::advectVelocity(u.view(), next.mutableView(), dt, AdvectionScheme::kMacCormack);
      const auto [lo, hi] = std::minmax_element(next.u[0].begin(), next.u[0].end());
      ASSERT_GE(*lo, 0.5f) << "dim " << dim << " step " << step;
      ASSERT_LE(*hi, 1.5f) << "dim " << dim << " step " << step;
      const auto [lo_y, hi_y] = std::minmax_element(next.u[1].begin(), next.u[1].end());
      ASSERT_GE(*lo_y, -0.2f);
      ASSERT_LE(*hi_y, 0.3f);
      u = next;
    }
  }
}

// Where the clamp is inactive, MacCormack is exactly the documented composition of two
// semi-Lagrangian steps (smooth data: the clamp acts on a few points at most).
TEST(AdvectionMacCormack, ComposesForwardAndBackwardSemiLagrangianSteps) {
  const GridShape shape = makeShape(3, 17, 1.0 / 17);
  const MacArrays vel(shape,
                      {[](const Point& x) { return 0.6 * std::sin(3.0 * x[1] + 0.2); },
                       [](const Point& x) { return 0.5 * std::cos(2.0 * x[2] - 0.3 * x[0]); },
                       [](const Point& x) { return 0.4 * std::sin(2.5 * x[0]); }});
  const std::vector<float> phi = cellField(
      shape, [](const Point& x) { return std::sin(4.0 * x[0]) * std::cos(3.0 * x[1]) + x[2]; });
  const double dt = 0.08;
  std::vector<float> forward(phi.size()), backward(phi.size()), mac_cormack(phi.size());
  cpu::advectCellScalar(vel.view(), shape, phi.data(), forward.data(), dt,
                        AdvectionScheme::kSemiLagrangian);
  cpu::advectCellScalar(vel.view(), shape, forward.data(), backward.data(), -dt,
                        AdvectionScheme::kSemiLagrangian);
  cpu::advectCellScalar(vel.view(), shape, phi.data(), mac_cormack.data(), dt,
                        AdvectionScheme::kMacCormack);
  std::size_t matching = 0;
  for (std::size_t i = 0; i < phi.size(); ++i) {
    const double composed = forward[i] + 0.5 * (phi[i] - backward[i]);
    if (std::abs(mac_cormack[i] - composed) <= 1e-6) ++matching;
  }
  EXPECT_GE(matching, phi.size() * 9 / 10) << matching << " of " << phi.size();
  EXPECT_NE(mac_cormack, forward);  // the correction is not zero
}

// A face touching a flagged cell (one of its two cells) takes the semi-Lagrangian value, every
// other face the unflagged MacCormack value, bit for bit.
TEST(AdvectionMacCormack, FlaggedCellsMakeTheirFacesFirstOrder) {
  for (int dim : {2, 3}) {
    const int n = dim == 3 ? 12 : 24;
    GridShape shape = makeShape(dim, n, 1.0 / n);
    shape.n[1] = n - 5;  // not cubic: the cell index of a face must use each axis' own count
    if (dim == 3) shape.n[2] = n - 3;
    const MacArrays in(shape, {[](const Point& x) { return std::sin(9 * x[1]) + 0.5; },
                               [](const Point& x) { return std::cos(11 * x[0]) - 0.2; },
                               [](const Point& x) { return std::sin(7 * x[0] + 5 * x[1]); }});
    std::vector<unsigned char> flags(shape.cellCount(), 0);
    std::mt19937 random(7);
    for (unsigned char& f : flags) f = random() % 5 == 0 ? 1 : 0;
    const double dt = 0.8 / n;
    MacArrays flagged(shape), plain(shape), first_order(shape);
    cpu::advectVelocity(in.view(), flagged.mutableView(), dt, AdvectionScheme::kMacCormack,
                        flags.data());
    cpu::advectVelocity(in.view(), plain.mutableView(), dt, AdvectionScheme::kMacCormack);
    cpu::advectVelocity(in.view(), first_order.mutableView(), dt, AdvectionScheme::kSemiLagrangian);
    for (int a = 0; a < dim; ++a) {
      std::size_t touching = 0, differing = 0;
      forEachPoint(shape, a, [&](std::size_t f, const Point&, const std::array<int, 3>& face) {
        bool touches = false;
        for (int side : {-1, 0}) {
          std::array<int, 3> c = face;
          c[a] += side;
          if (c[a] < 0 || c[a] >= shape.n[a]) continue;
          const std::size_t cell =
              static_cast<std::size_t>(c[0] + shape.n[0] * (c[1] + shape.n[1] * c[2]));
          touches = touches || flags[cell];
        }
        const float expected = touches ? first_order.u[a][f] : plain.u[a][f];
        EXPECT_EQ(flagged.u[a][f], expected) << "dim " << dim << " axis " << a << " face " << f;
        touching += touches ? 1 : 0;
        differing += first_order.u[a][f] != plain.u[a][f] ? 1 : 0;
      });
      EXPECT_GT(touching, 0u);
      EXPECT_GT(differing, flagged.u[a].size() / 2);  // the two schemes differ: the test can fail
    }
  }
}

// ---- argument checks -----------------------------------------------------------------------

TEST(AdvectionArguments, RejectsBadShapesAndAliasedArrays) {
  const GridShape shape = makeShape(3, 4, 0.25);
  MacArrays a(shape), b(shape);
  EXPECT_THROW(
      cpu::advectVelocity(a.view(), a.mutableView(), 0.1, AdvectionScheme::kSemiLagrangian),
      std::invalid_argument);
  GridShape flat = shape;
  flat.dim = 2;  // n[2] = 4: not a 2D shape
  ConstMacView bad = a.view();
  bad.shape = flat;
  EXPECT_THROW(cpu::advectVelocity(bad, b.mutableView(), 0.1, AdvectionScheme::kMacCormack),
               std::invalid_argument);
  const MacArrays other(makeShape(3, 5, 0.25));
  EXPECT_THROW(
      cpu::advectVelocity(other.view(), b.mutableView(), 0.1, AdvectionScheme::kMacCormack),
      std::invalid_argument);
  std::vector<float> phi(shape.cellCount(), 1.0f);
  EXPECT_THROW(cpu::advectCellScalar(a.view(), shape, phi.data(), phi.data(), 0.1,
                                     AdvectionScheme::kSemiLagrangian),
               std::invalid_argument);
  EXPECT_THROW(cpu::advectCellScalar(a.view(), makeShape(3, 5, 0.25), phi.data(), phi.data() + 1,
                                     0.1, AdvectionScheme::kSemiLagrangian),
               std::invalid_argument);
}

}  // namespace
}  // namespace bubblesim
