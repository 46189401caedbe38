// Tests of the CPU MGPCG Poisson solver (cpu/flow/poisson_mgpcg.h): second-order accuracy on a
// manufactured solution, iteration bounds with 1000:1 coefficient jumps, a gas bubble at a large
// pressure offset (beyond float p), the singular (all-Neumann) case, isolated cells, warm start,
// symmetry of the V-cycle, odd sizes, and the double operator and true residual.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "core/flow/solve_failure.h"
#include "cpu/flow/poisson_mgpcg.h"
#include "tests/support/poisson_problems.h"

namespace bubblesim {
namespace {

constexpr double kPi = 3.14159265358979323846;

using OwnedProblem = testing::OwnedPoissonProblem;

GridShape makeShape(int dim, int nx, int ny, int nz, double dx) {
  GridShape s;
  s.dim = dim;
  s.n[0] = nx;
  s.n[1] = ny;
  s.n[2] = dim == 3 ? nz : 1;
  s.dx = dx;
  return s;
}

struct FaceSite {
  int axis;
  int index[3];  // face index; index[axis] in [0, n[axis]]
  double x[3];   // face centre in world space
  bool on_boundary;
};

// Sets every face weight to weight_of(face).
OwnedProblem makeProblem(const GridShape& shape,
                         const std::function<float(const FaceSite&)>& weight_of) {
  OwnedProblem p;
  p.shape = shape;
  for (int a = 0; a < shape.dim; ++a) {
    p.weight[a].resize(shape.faceCount(a));
    int fn[3] = {shape.n[0], shape.n[1], shape.n[2]};
    fn[a] += 1;
    std::size_t idx = 0;
    for (int k = 0; k < fn[2]; ++k)
      for (int j = 0; j < fn[1]; ++j)
        for (int i = 0; i < fn[0]; ++i, ++idx) {
          FaceSite f{a, {i, j, k}, {}, false};
          for (int b = 0; b < 3; ++b)
            f.x[b] =
                shape.origin[b] + (f.index[b] + 0.5) * shape.dx - (b == a ? 0.5 * shape.dx : 0.0);
          f.on_boundary = f.index[a] == 0 || f.index[a] == shape.n[a];
          p.weight[a][idx] = weight_of(f);
        }
  }
  return p;
}

std::vector<double> cellCentre(const GridShape& s, std::size_t c) {
  const int i = static_cast<int>(c % s.n[0]);
  const int j = static_cast<int>((c / s.n[0]) % s.n[1]);
  const int k = static_cast<int>(c / (static_cast<std::size_t>(s.n[0]) * s.n[1]));
  return {s.origin[0] + (i + 0.5) * s.dx, s.origin[1] + (j + 0.5) * s.dx,
          s.origin[2] + (k + 0.5) * s.dx};
}

std::vector<float> randomVector(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<float> v(n);
  for (float& x : v) x = u(rng);
  return v;
}

double dot(const std::vector<float>& a, const std::vector<float>& b) {
  double s = 0.0;
  for (std::size_t c = 0; c < a.size(); ++c) s += static_cast<double>(a[c]) * b[c];
  return s;
}

// ||b - A p||_2 / ||b||_2 in double, computed here independently of the solver's bookkeeping.
double relativeResidual(const OwnedProblem& p, const std::vector<float>& b,
                        const std::vector<double>& x) {
  std::vector<double> ax(b.size());
  cpu::applyPoissonOperator(p.view(), x.data(), ax.data());
  double rr = 0.0, bb = 0.0;
  for (std::size_t c = 0; c < b.size(); ++c) {
    const double r = static_cast<double>(b[c]) - ax[c];
    rr += r * r;
    bb += static_cast<double>(b[c]) * b[c];
  }
  return std::sqrt(rr / bb);
}

// Unpreconditioned CG (float vectors, double iterate and dots): how far `iterations` of it get.
double plainCgResidual(const OwnedProblem& p, const std::vector<float>& b, int iterations) {
  const std::size_t n = b.size();
  std::vector<float> r = b, d = b, q(n);
  std::vector<double> x(n, 0.0);
  double rr = dot(r, r);
  for (int it = 0; it < iterations; ++it) {
    cpu::applyPoissonOperator(p.view(), d.data(), q.data());
    const float alpha = static_cast<float>(rr / dot(d, q));
    for (std::size_t c = 0; c < n; ++c) {
      x[c] += static_cast<double>(alpha) * d[c];
      r[c] -= alpha * q[c];
    }
    const double rr_next = dot(r, r);
    const float beta = static_cast<float>(rr_next / rr);
    rr = rr_next;
    for (std::size_t c = 0; c < n; ++c) d[c] = r[c] + beta * d[c];
  }
  return relativeResidual(p, b, x);
}

// Manufactured solution u = prod sin(pi x_a) on [0,1]^dim with w = 1 + (x + y + z)/2 and
// f = -div(w grad u). The grid puts the ghost cells' centres (where the operator reads p = 0
// behind an open face) on x_a = 0 and 1, so u is the continuous solution of the discrete problem.
double manufacturedMaxError(int dim, int n) {
  const double dx = 1.0 / (n + 1);
  GridShape shape = makeShape(dim, n, n, n, dx);
  for (int a = 0; a < 3; ++a) shape.origin[a] = a < dim ? 0.5 * dx : 0.5;
  auto w = [dim](const double* x) {
    double s = 0.0;
    for (int a = 0; a < dim; ++a) s += x[a];
    return 1.0 + 0.5 * s;
  };
  const OwnedProblem problem =
      makeProblem(shape, [&](const FaceSite& f) { return static_cast<float>(w(f.x)); });
  const std::size_t cells = shape.cellCount();
  std::vector<float> b(cells);
  std::vector<double> p(cells, 0.0), exact(cells);
  for (std::size_t c = 0; c < cells; ++c) {
    const std::vector<double> x = cellCentre(shape, c);
    double u = 1.0, grad_w_dot_grad_u = 0.0;
    for (int a = 0; a < dim; ++a) u *= std::sin(kPi * x[a]);
    for (int a = 0; a < dim; ++a) {
      double du = kPi * std::cos(kPi * x[a]);
      for (int b2 = 0; b2 < dim; ++b2)
        if (b2 != a) du *= std::sin(kPi * x[b2]);
      grad_w_dot_grad_u += 0.5 * du;
    }
    exact[c] = u;
    b[c] = static_cast<float>(-grad_w_dot_grad_u + w(x.data()) * dim * kPi * kPi * u);
  }
  // Ask for far more than float p could give (its round-off floor is near 1e-4 here): the double
  // iterate gets there, and the solver error is negligible against the discretisation error.
  PoissonSettings settings;
  settings.tolerance = 1e-9;
  settings.max_iterations = 100;
  cpu::MgpcgSolverCpu solver;
  const PoissonResult result = solver.solve(problem.view(), b.data(), p.data(), settings);
  EXPECT_TRUE(result.converged) << "dim " << dim << " n " << n << " " << result.relative_residual;
  EXPECT_LE(relativeResidual(problem, b, p), 1e-9) << "dim " << dim << " n " << n;
  EXPECT_LT(result.iterations, 100) << "dim " << dim << " n " << n;
  double max_error = 0.0;
  for (std::size_t c = 0; c < cells; ++c)
    max_error = std::max(max_error, std::abs(p[c] - exact[c]));
  return max_error;
}

void expectSecondOrder(int dim) {
  const double e1 = manufacturedMaxError(dim, 15);
  const double e2 = manufacturedMaxError(dim, 31);
  const double e3 = manufacturedMaxError(dim, 63);
  const double order12 = std::log2(e1 / e2), order23 = std::log2(e2 / e3);
  EXPECT_GE(order12, 1.8) << e1 << " " << e2;
  EXPECT_LE(order12, 2.2) << e1 << " " << e2;
  EXPECT_GE(order23, 1.8) << e2 << " " << e3;
  EXPECT_LE(order23, 2.2) << e2 << " " << e3;
}

// Unit box at n^dim, open (Dirichlet) on every side, w = w_inside in the disc/ball of radius
// 0.25 at the centre and 1 outside.
OwnedProblem discProblem(int dim, int n, float w_inside) {
  const GridShape shape = makeShape(dim, n, n, n, 1.0 / n);
  return makeProblem(shape, [&](const FaceSite& f) {
    double r2 = 0.0;
    for (int a = 0; a < dim; ++a) r2 += (f.x[a] - 0.5) * (f.x[a] - 0.5);
    return r2 < 0.25 * 0.25 ? w_inside : 1.0f;
  });
}

// Random weights in [0.001, 1], about one face in ten closed; the domain faces open or closed.
OwnedProblem randomProblem(const GridShape& shape, bool open_boundary, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> weight(0.001f, 1.0f);
  std::uniform_real_distribution<float> u01(0.0f, 1.0f);
  return makeProblem(shape, [&](const FaceSite& f) {
    const float w = weight(rng);
    if (f.on_boundary && !open_boundary) return 0.0f;
    return u01(rng) < 0.1f ? 0.0f : w;
  });
}

PoissonSettings tolerance(double tol, int max_iterations = 200) {
  PoissonSettings s;
  s.tolerance = tol;
  s.max_iterations = max_iterations;
  return s;
}

TEST(TestPoissonMgpcg, HierarchyHalvesEachAxisRoundingUp) {
  const GridShape fine = makeShape(2, 37, 23, 1, 0.1);
  const GridShape coarse = coarsenedShape(fine);
  EXPECT_EQ(coarse.n[0], 19);
  EXPECT_EQ(coarse.n[1], 12);
  EXPECT_EQ(coarse.n[2], 1);
  EXPECT_DOUBLE_EQ(coarse.dx, 0.2);
  // 37x23 -> 19x12 -> 10x6 -> 5x3 -> 3x2
  EXPECT_EQ(multigridLevelCount(fine), 5);
  EXPECT_EQ(multigridLevelCount(makeShape(3, 4, 4, 4, 1.0)), 1);
}

TEST(TestPoissonMgpcg, CoarseWeightsAverageAndKeepClosedAndOpenFaces) {
  // 2D 5x4, open domain faces; a wall (w = 0) on the x faces at i = 2 for every row.
  const GridShape shape = makeShape(2, 5, 4, 1, 1.0);
  const OwnedProblem fine = makeProblem(shape, [](const FaceSite& f) {
    if (f.axis == 0 && f.index[0] == 2) return 0.0f;
    return f.axis == 0 ? 1.0f + f.index[1] : 0.5f;  // x faces vary along y
  });
  const GridShape cs = coarsenedShape(shape);  // 3x2
  std::vector<float> cx(cs.faceCount(0)), cy(cs.faceCount(1));
  float* coarse[3] = {cx.data(), cy.data(), nullptr};
  cpu::coarsenFaceWeights(fine.view(), coarse);
  auto at_x = [&](int i, int j) { return cx[static_cast<std::size_t>(i + (cs.n[0] + 1) * j)]; };
  EXPECT_FLOAT_EQ(at_x(0, 0), 1.5f);  // fine x faces (0, 0..1): (1 + 2) / 2
  EXPECT_FLOAT_EQ(at_x(0, 1), 3.5f);  // fine x faces (0, 2..3)
  EXPECT_FLOAT_EQ(at_x(1, 0), 0.0f);  // fine x faces (2, 0..1): the wall stays closed
  EXPECT_FLOAT_EQ(at_x(3, 1), 3.5f);  // odd size: the coarse boundary face maps to fine i = 5
  for (float w : cy) EXPECT_FLOAT_EQ(w, 0.5f);  // the lone last column averages one face
}

TEST(TestPoissonMgpcg, SecondOrderConvergence2D) {
  expectSecondOrder(2);
}
TEST(TestPoissonMgpcg, SecondOrderConvergence3D) {
  expectSecondOrder(3);
}

TEST(TestPoissonMgpcg, ThousandToOneJumpConvergesInFewIterations) {
  // Measured: 10 iterations at 64^2 (2 sweeps before and after, coarsest 4^2). Plain CG is
  // nowhere near 1e-6 after the same bound.
  constexpr int kBound = 15;
  const OwnedProblem problem = discProblem(2, 64, 1e-3f);
  const std::vector<float> b = randomVector(problem.shape.cellCount(), 7);
  std::vector<double> p(b.size(), 0.0);
  cpu::MgpcgSolverCpu solver;
  const PoissonResult result = solver.solve(problem.view(), b.data(), p.data(), tolerance(1e-6));
  EXPECT_TRUE(result.converged);
  EXPECT_LE(result.iterations, kBound);
  EXPECT_LE(result.relative_residual, 1e-6);
  EXPECT_NEAR(relativeResidual(problem, b, p), result.relative_residual, 1e-7);
  EXPECT_GT(plainCgResidual(problem, b, kBound), 1e-3);
}

TEST(TestPoissonMgpcg, ThousandToOneJump3D) {
  const OwnedProblem problem = discProblem(3, 32, 1e-3f);
  const std::vector<float> b = randomVector(problem.shape.cellCount(), 8);
  std::vector<double> p(b.size(), 0.0);
  cpu::MgpcgSolverCpu solver;
  const PoissonResult result = solver.solve(problem.view(), b.data(), p.data(), tolerance(1e-6));
  EXPECT_TRUE(result.converged);
  EXPECT_LE(result.iterations, 15);
  EXPECT_LE(relativeResidual(problem, b, p), 1e-6);
}

// p rounded to float, back in double.
std::vector<double> roundedToFloat(const std::vector<double>& p) {
  std::vector<double> out(p.size());
  for (std::size_t c = 0; c < p.size(); ++c) out[c] = static_cast<float>(p[c]);
  return out;
}

TEST(TestPoissonMgpcg, HighWeightInclusionConvergesBelowTheFloatFloor) {
  // w = 1000 inside the disc: p is nearly flat there but not small, and its float rounding alone
  // leaves ||b - A p|| / ||b|| near 1e-4 (float p stopped there). The double iterate does not.
  const OwnedProblem problem = discProblem(2, 64, 1e3f);
  const std::vector<float> b = randomVector(problem.shape.cellCount(), 9);
  std::vector<double> p(b.size(), 0.0);
  cpu::MgpcgSolverCpu solver;
  const PoissonResult result = solver.solve(problem.view(), b.data(), p.data(), tolerance(1e-6));
  EXPECT_TRUE(result.converged) << result.relative_residual;
  EXPECT_LE(result.iterations, 20);  // measured: 11
  EXPECT_LE(result.relative_residual, 1e-6);
  EXPECT_NEAR(relativeResidual(problem, b, p), result.relative_residual,
              1e-2 * result.relative_residual);
  EXPECT_GT(relativeResidual(problem, b, roundedToFloat(p)), 1e-5);
}

// A tolerance at double round-off is the degenerate case that still stops at a floor: the solve
// returns unconverged, reporting the true residual, after a bounded number of iterations.
TEST(TestPoissonMgpcg, ToleranceBelowDoubleRoundOffStopsAtTheFloor) {
  const OwnedProblem problem = discProblem(2, 64, 1e3f);
  const std::vector<float> b = randomVector(problem.shape.cellCount(), 9);
  std::vector<double> p(b.size(), 0.0);
  cpu::MgpcgSolverCpu solver;
  const PoissonResult result =
      solver.solve(problem.view(), b.data(), p.data(), tolerance(1e-17, 400));
  EXPECT_FALSE(result.converged);
  EXPECT_LT(result.iterations, 80);  // measured: 44, down to 5.6e-14
  EXPECT_LT(result.relative_residual, 1e-11);
  EXPECT_NEAR(relativeResidual(problem, b, p), result.relative_residual,
              1e-2 * result.relative_residual);
}

// The first projection of a gas bubble (rho = 1) of radius 0.25 in liquid (rho = 1000) in the
// unit box at n^3, as in tools/bench_poisson.cpp: w = 1/rho at the face centres, open top, walls
// elsewhere, b = g/dx on the bottom layer. p is the hydrostatic head, ~1e4 at the bottom; inside
// the bubble, where w = 1, it is flat at that offset, and float p alone leaves a residual ~1e-2.
OwnedProblem bubbleProblem(int n) {
  const GridShape shape = makeShape(3, n, n, n, 1.0 / n);
  return makeProblem(shape, [&](const FaceSite& f) {
    double r2 = 0.0;
    for (int a = 0; a < 3; ++a) r2 += (f.x[a] - 0.5) * (f.x[a] - 0.5);
    const bool open_top = f.axis == 2 && f.index[2] == n;
    if (f.on_boundary && !open_top) return 0.0f;
    return r2 < 0.25 * 0.25 ? 1.0f : static_cast<float>(1.0 / 1000.0);
  });
}

TEST(TestPoissonMgpcg, BubbleAtLargePressureOffsetConverges) {
  constexpr int kN = 64;
  const OwnedProblem problem = bubbleProblem(kN);
  std::vector<float> b(problem.shape.cellCount(), 0.0f);
  for (std::size_t c = 0; c < static_cast<std::size_t>(kN) * kN; ++c)
    b[c] = static_cast<float>(9.81 * kN);
  std::vector<double> p(b.size(), 0.0);
  cpu::MgpcgSolverCpu solver;
  const PoissonResult result = solver.solve(problem.view(), b.data(), p.data(), tolerance(1e-6));
  // Measured: 15 iterations (float p stopped after 17 at 1.2e-2).
  EXPECT_TRUE(result.converged) << result.relative_residual;
  EXPECT_LE(result.iterations, 25);
  EXPECT_LE(relativeResidual(problem, b, p), 1e-6);
  EXPECT_NEAR(relativeResidual(problem, b, p), result.relative_residual, 1e-8);
  // The same solution in float could not pass: its rounding alone is far above the tolerance.
  EXPECT_GT(relativeResidual(problem, b, roundedToFloat(p)), 1e-3);
  // And it is the hydrostatic head: p at the bottom centre ~ g (rho_liquid * 0.5 + rho_gas * 0.5).
  const double bottom_centre = p[static_cast<std::size_t>(kN / 2 + kN * (kN / 2))];
  EXPECT_GT(bottom_centre, 4.0e3);
  EXPECT_LT(bottom_centre, 1.0e4);
}

TEST(TestPoissonMgpcg, DoubleOperatorAndTrueResidual) {
  const OwnedProblem problem = randomProblem(makeShape(3, 13, 9, 7, 0.1), true, 61);
  const std::size_t n = problem.shape.cellCount();
  const std::vector<float> b = randomVector(n, 62), xf = randomVector(n, 63);
  std::vector<double> x(n);
  for (std::size_t c = 0; c < n; ++c) x[c] = 1e3 + xf[c] + 1e-9 * static_cast<double>(c);
  std::vector<double> ax(n);
  cpu::applyPoissonOperator(problem.view(), x.data(), ax.data());
  std::vector<float> r(n);
  const double rr = cpu::trueResidual(problem.view(), b.data(), x.data(), r.data());
  double rr_expected = 0.0;
  for (std::size_t c = 0; c < n; ++c) {
    const double rc = static_cast<double>(b[c]) - ax[c];
    EXPECT_EQ(r[c], static_cast<float>(rc)) << c;
    rr_expected += rc * rc;
  }
  EXPECT_NEAR(rr, rr_expected, 1e-12 * rr_expected);
  // The constant offset 1e3 cancels in the double operator (a float one would lose it to
  // rounding): A x equals A (x - 1e3) except through the open domain faces.
  std::vector<double> shifted(n), a_shifted(n), ones(n, 1e3), a_ones(n);
  for (std::size_t c = 0; c < n; ++c) shifted[c] = x[c] - 1e3;
  cpu::applyPoissonOperator(problem.view(), shifted.data(), a_shifted.data());
  cpu::applyPoissonOperator(problem.view(), ones.data(), a_ones.data());
  for (std::size_t c = 0; c < n; ++c)
    EXPECT_NEAR(ax[c], a_shifted[c] + a_ones[c], 1e-9 * (std::abs(ax[c]) + 1.0)) << c;
}

std::size_t faceOf(const GridShape& s, int axis, int i, int j, int k) {
  const std::size_t n0 = static_cast<std::size_t>(s.n[0] + (axis == 0));
  const std::size_t n1 = static_cast<std::size_t>(s.n[1] + (axis == 1));
  return static_cast<std::size_t>(i) + n0 * (static_cast<std::size_t>(j) + n1 * k);
}

// Closes every face of cell (i, j, k).
void isolateCell(OwnedProblem& p, int i, int j, int k) {
  for (int a = 0; a < p.shape.dim; ++a) {
    int hi[3] = {i, j, k};
    hi[a] += 1;
    p.weight[a][faceOf(p.shape, a, i, j, k)] = 0.0f;
    p.weight[a][faceOf(p.shape, a, hi[0], hi[1], hi[2])] = 0.0f;
  }
}

// Whether each cell has an open face (isolated cells, all faces closed, are left out).
std::vector<bool> activeCells(const OwnedProblem& p) {
  const GridShape& s = p.shape;
  std::vector<bool> active(s.cellCount(), false);
  std::size_t c = 0;
  for (int k = 0; k < s.n[2]; ++k)
    for (int j = 0; j < s.n[1]; ++j)
      for (int i = 0; i < s.n[0]; ++i, ++c)
        for (int a = 0; a < s.dim; ++a) {
          int hi[3] = {i, j, k};
          hi[a] += 1;
          if (p.weight[a][faceOf(s, a, i, j, k)] > 0.0f ||
              p.weight[a][faceOf(s, a, hi[0], hi[1], hi[2])] > 0.0f)
            active[c] = true;
        }
  return active;
}

// b with its mean over the active cells removed there, and 0 on isolated cells.
std::vector<float> compatibleRhs(const std::vector<float>& b, const std::vector<bool>& active) {
  double sum = 0.0, count = 0.0;
  for (std::size_t c = 0; c < b.size(); ++c)
    if (active[c]) {
      sum += b[c];
      count += 1.0;
    }
  std::vector<float> out(b.size(), 0.0f);
  for (std::size_t c = 0; c < b.size(); ++c)
    if (active[c]) out[c] = static_cast<float>(b[c] - sum / count);
  return out;
}

// All domain faces closed (A singular): the solution is mean-free, and the residual reported is
// the one of the compatible system b - mean(b); isolated cells stay 0.
void expectMeanFreeSolve(const GridShape& shape) {
  OwnedProblem problem = randomProblem(shape, false, 11);
  isolateCell(problem, 3, 2, 0);
  isolateCell(problem, shape.n[0] - 1, shape.n[1] - 1, shape.n[2] - 1);  // a corner
  const std::vector<bool> active = activeCells(problem);
  std::vector<float> b = randomVector(shape.cellCount(), 12);
  for (float& v : b) v += 0.5f;  // incompatible: nonzero mean
  std::vector<double> p(b.size(), 3.0);
  cpu::MgpcgSolverCpu solver;
  // 1e-6: with float p these random 1000:1 weights put the round-off floor near 1.5e-6 in 2D.
  const PoissonResult result = solver.solve(problem.view(), b.data(), p.data(), tolerance(1e-6));
  EXPECT_TRUE(result.converged) << result.iterations << " " << result.relative_residual;
  EXPECT_LE(result.iterations, 20);  // measured: 12 (2D), 9 (3D)
  double p_sum = 0.0, p_max = 0.0;
  for (std::size_t c = 0; c < p.size(); ++c) {
    if (!active[c]) {
      EXPECT_EQ(p[c], 0.0) << "isolated cell " << c;
    }
    p_sum += p[c];
    p_max = std::max(p_max, std::abs(p[c]));
  }
  EXPECT_LT(std::abs(p_sum) / static_cast<double>(p.size()), 1e-9 * p_max);
  const double residual = relativeResidual(problem, compatibleRhs(b, active), p);
  EXPECT_LE(residual, 1.1e-6);
  EXPECT_NEAR(residual, result.relative_residual, 1e-8);
}

TEST(TestPoissonMgpcg, AllNeumannIsMeanFree2D) {
  expectMeanFreeSolve(makeShape(2, 48, 40, 1, 0.02));
}
TEST(TestPoissonMgpcg, AllNeumannIsMeanFree3D) {
  expectMeanFreeSolve(makeShape(3, 20, 17, 12, 0.05));
}

TEST(TestPoissonMgpcg, IsolatedCellsStayZeroAndAreLeftOut) {
  OwnedProblem problem = discProblem(2, 40, 1e-3f);
  isolateCell(problem, 0, 0, 0);    // a corner, on the open domain boundary
  isolateCell(problem, 20, 20, 0);  // inside the heavy disc
  isolateCell(problem, 7, 31, 0);
  const std::vector<bool> active = activeCells(problem);
  const std::vector<float> b = randomVector(problem.shape.cellCount(), 13);
  std::vector<double> p(b.size(), 5.0);
  cpu::MgpcgSolverCpu solver;
  const PoissonResult result = solver.solve(problem.view(), b.data(), p.data(), tolerance(1e-6));
  EXPECT_TRUE(result.converged);
  std::vector<float> b_active = b;
  for (std::size_t c = 0; c < b.size(); ++c)
    if (!active[c]) {
      EXPECT_EQ(p[c], 0.0);
      b_active[c] = 0.0f;
    }
  EXPECT_LE(relativeResidual(problem, b_active, p), 1.1e-6);
}

TEST(TestPoissonMgpcg, EveryCellIsolatedOrZeroRhsGivesZero) {
  OwnedProblem problem = discProblem(2, 16, 1.0f);
  std::vector<float> b(problem.shape.cellCount(), 0.0f);
  std::vector<double> p(b.size(), 2.0);
  cpu::MgpcgSolverCpu solver;
  PoissonResult result = solver.solve(problem.view(), b.data(), p.data(), tolerance(1e-6));
  EXPECT_TRUE(result.converged);
  EXPECT_EQ(result.iterations, 0);
  EXPECT_EQ(result.relative_residual, 0.0);
  for (double v : p) EXPECT_EQ(v, 0.0);
  for (int a = 0; a < 2; ++a) std::fill(problem.weight[a].begin(), problem.weight[a].end(), 0.0f);
  std::fill(b.begin(), b.end(), 1.0f);
  result = solver.solve(problem.view(), b.data(), p.data(), tolerance(1e-6));
  EXPECT_TRUE(result.converged);
  EXPECT_EQ(result.iterations, 0);
  for (double v : p) EXPECT_EQ(v, 0.0);
}

TEST(TestPoissonMgpcg, WarmStartFromTheSolutionReturnsAtOnce) {
  const OwnedProblem problem = discProblem(3, 24, 1e-3f);
  const std::vector<float> b = randomVector(problem.shape.cellCount(), 21);
  std::vector<double> p(b.size(), 0.0);
  cpu::MgpcgSolverCpu solver;
  const PoissonResult cold = solver.solve(problem.view(), b.data(), p.data(), tolerance(1e-6));
  ASSERT_TRUE(cold.converged);
  EXPECT_GT(cold.iterations, 3);
  const PoissonResult warm = solver.solve(problem.view(), b.data(), p.data(), tolerance(1e-6));
  EXPECT_TRUE(warm.converged);
  EXPECT_LE(warm.iterations, 1);
}

// <M r1, r2> = <r1, M r2> to float round-off, and <M r, r> > 0.
void expectSymmetricVCycle(const GridShape& shape, bool open_boundary) {
  const OwnedProblem problem = randomProblem(shape, open_boundary, 31);
  const std::size_t n = shape.cellCount();
  const std::vector<float> r1 = randomVector(n, 32), r2 = randomVector(n, 33);
  std::vector<float> z1(n), z2(n);
  cpu::applyVCycle(problem.view(), r1.data(), z1.data());
  cpu::applyVCycle(problem.view(), r2.data(), z2.data());
  const double scale = std::sqrt(dot(z1, z1) * dot(r2, r2));
  EXPECT_NEAR(dot(z1, r2), dot(r1, z2), 1e-5 * scale)
      << shape.n[0] << "x" << shape.n[1] << " open " << open_boundary;
  EXPECT_GT(dot(z1, r1), 0.0);
}

TEST(TestPoissonMgpcg, VCycleIsSymmetric2D) {
  expectSymmetricVCycle(makeShape(2, 37, 23, 1, 0.1), true);
  expectSymmetricVCycle(makeShape(2, 32, 32, 1, 0.1), false);
}

TEST(TestPoissonMgpcg, VCycleIsSymmetric3D) {
  expectSymmetricVCycle(makeShape(3, 19, 12, 9, 0.1), true);
  expectSymmetricVCycle(makeShape(3, 16, 16, 16, 0.1), false);
}

TEST(TestPoissonMgpcg, NonPowerOfTwoSizes) {
  for (const GridShape& shape : {makeShape(2, 37, 23, 1, 0.05), makeShape(3, 21, 13, 9, 0.05)}) {
    const OwnedProblem problem = randomProblem(shape, true, 41);
    const std::vector<float> b = randomVector(shape.cellCount(), 42);
    std::vector<double> p(b.size(), 0.0);
    cpu::MgpcgSolverCpu solver;
    const PoissonResult result = solver.solve(problem.view(), b.data(), p.data(), tolerance(1e-6));
    EXPECT_TRUE(result.converged) << shape.n[0] << "x" << shape.n[1] << "x" << shape.n[2];
    EXPECT_LE(result.iterations, 30);
    std::vector<float> b_active = b;
    const std::vector<bool> active = activeCells(problem);
    for (std::size_t c = 0; c < b.size(); ++c)
      if (!active[c]) b_active[c] = 0.0f;
    EXPECT_LE(relativeResidual(problem, b_active, p), 1.1e-6);
  }
}

TEST(TestPoissonMgpcg, SolverIsReusedAcrossShapes) {
  cpu::MgpcgSolverCpu solver;
  for (int n : {24, 17, 24}) {
    const OwnedProblem problem = discProblem(2, n, 1e-3f);
    const std::vector<float> b = randomVector(problem.shape.cellCount(), 50 + n);
    std::vector<double> p(b.size(), 0.0);
    const PoissonResult result = solver.solve(problem.view(), b.data(), p.data(), tolerance(1e-6));
    EXPECT_TRUE(result.converged) << n;
    EXPECT_LE(relativeResidual(problem, b, p), 1.1e-6) << n;
  }
}

}  // namespace
}  // namespace bubblesim

namespace bubblesim {
namespace {

// A solve whose residual is no number blew up: the message says so instead of asking for more
// iterations (issue #20: "residual -nan, raise max_iterations").
TEST(TestSolveFailure, ANanResidualIsReportedAsABlowUp) {
  const std::string nan = solveFailure(3, 200, std::nan(""), 1e-6);
  EXPECT_NE(nan.find("NaN after 3 iterations"), std::string::npos) << nan;
  EXPECT_EQ(nan.find("raise"), std::string::npos) << nan;
  EXPECT_NE(solveFailure(3, 200, INFINITY, 1e-6).find("infinite"), std::string::npos);
  const std::string slow = solveFailure(200, 200, 3e-5, 1e-6);
  EXPECT_NE(slow.find("200 of at most 200 iterations"), std::string::npos) << slow;
  EXPECT_NE(slow.find("raise /method/pressure/max_iterations"), std::string::npos) << slow;
  // Stopped before the iterations ran out (a crafted checkpoint stalled at 0 of 500): more
  // iterations are not the advice.
  const std::string stalled = solveFailure(0, 500, 90.3, 1e-6);
  EXPECT_NE(stalled.find("stopped early"), std::string::npos) << stalled;
  EXPECT_EQ(stalled.find("raise"), std::string::npos) << stalled;
}

}  // namespace
}  // namespace bubblesim
