// CUDA viscous step (cuda/viscosity_cg.h) against its CPU twin (cpu/flow/viscosity_cg.h) on
// random problems: 2D and 3D grids of odd sizes, every boundary kind on some side, μ per cell
// with jumps of 1e3 and inviscid (μ = 0) cells, ρ_f per face over three decades, a random
// velocity. Assembly and operator share their arithmetic and round alike (no fused
// multiply-adds on either side): they must agree to 1e-12; the solve differs only in the order
// of the dot products' additions: velocities within 1e-5 of the CPU's, both converged.
// Skips without a GPU.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "cpu/flow/viscosity_cg.h"
#include "cuda/device_query.h"
#include "cuda/viscosity_cg.h"

namespace bubblesim {
namespace {

class ViscosityGpu : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string why;
    if (cuda::deviceCount(&why) == 0) GTEST_SKIP() << "no CUDA device: " << why;
  }
};

struct RandomProblem {
  ViscosityProblem problem;
  std::vector<double> mu, rho[3];
  std::vector<float> u[3];

  RandomProblem(int dim, int nx, int ny, int nz, unsigned seed) {
    std::mt19937 rng(seed);
    GridShape& s = problem.shape;
    s.dim = dim;
    s.n[0] = nx;
    s.n[1] = ny;
    s.n[2] = dim == 3 ? nz : 1;
    s.dx = 0.03;
    // Sides cycle through the kinds (no-slip, free-slip, open) with the seed.
    for (int a = 0; a < dim; ++a)
      for (int side = 0; side < 2; ++side) {
        const int kind = static_cast<int>((seed + 2 * a + side) % 3);
        problem.no_slip[a][side] = kind == 0;
        problem.open[a][side] = kind == 2;
      }
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    mu.resize(s.cellCount());
    for (double& m : mu) {
      const double pick = unit(rng);
      m = pick < 0.1 ? 0.0 : (pick < 0.55 ? 1e-3 : 1.0) * (0.5 + unit(rng));
    }
    problem.cell_viscosity = mu.data();
    std::uniform_real_distribution<float> speed(-1.0f, 1.0f);
    for (int a = 0; a < dim; ++a) {
      rho[a].resize(s.faceCount(a));
      for (double& r : rho[a]) r = std::pow(10.0, 3.0 * unit(rng));
      problem.face_density[a] = rho[a].data();
      u[a].resize(s.faceCount(a));
      for (float& v : u[a]) v = speed(rng);
    }
  }
  ConstMacView velocity() const {
    ConstMacView v{problem.shape, {nullptr, nullptr, nullptr}};
    for (int a = 0; a < problem.shape.dim; ++a) v.u[a] = u[a].data();
    return v;
  }
};

double maxRelativeDifference(const std::vector<double>& gpu, const std::vector<double>& cpu) {
  double scale = 0.0, diff = 0.0;
  EXPECT_EQ(gpu.size(), cpu.size());
  for (std::size_t i = 0; i < cpu.size() && i < gpu.size(); ++i) {
    scale = std::max(scale, std::abs(cpu[i]));
    diff = std::max(diff, std::abs(gpu[i] - cpu[i]));
  }
  return scale > 0.0 ? diff / scale : diff;
}

struct Case {
  int dim, nx, ny, nz;
};
const Case kCases[] = {{2, 37, 23, 1}, {2, 64, 64, 1}, {3, 19, 13, 11}, {3, 32, 17, 24}};
constexpr double kDt = 0.02;

TEST_F(ViscosityGpu, AssemblyMatchesTheCpu) {
  unsigned seed = 1;
  for (const Case& c : kCases) {
    const RandomProblem random(c.dim, c.nx, c.ny, c.nz, seed++);
    for (int axis = 0; axis < c.dim; ++axis) {
      ViscousSystem cpu_system, gpu_system;
      cpu::assembleViscousSystem(random.problem, random.velocity(), axis, kDt, cpu_system);
      cuda::assembleViscousSystem(random.problem, random.velocity(), axis, kDt, gpu_system);
      const std::string where = std::to_string(c.dim) + "D " + std::to_string(c.nx) + "x" +
                                std::to_string(c.ny) + " axis " + std::to_string(axis);
      EXPECT_LE(maxRelativeDifference(gpu_system.diagonal, cpu_system.diagonal), 1e-12) << where;
      EXPECT_LE(maxRelativeDifference(gpu_system.rhs, cpu_system.rhs), 1e-12) << where;
      EXPECT_LE(maxRelativeDifference(gpu_system.solution, cpu_system.solution), 1e-12) << where;
      for (int b = 0; b < c.dim; ++b)
        EXPECT_LE(maxRelativeDifference(gpu_system.coupling[b], cpu_system.coupling[b]), 1e-12)
            << where << " coupling " << b;
    }
  }
}

TEST_F(ViscosityGpu, OperatorMatchesTheCpu) {
  unsigned seed = 11;
  for (const Case& c : kCases) {
    const RandomProblem random(c.dim, c.nx, c.ny, c.nz, seed++);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> value(-1.0, 1.0);
    for (int axis = 0; axis < c.dim; ++axis) {
      ViscousSystem system;
      cpu::assembleViscousSystem(random.problem, random.velocity(), axis, kDt, system);
      std::vector<double> x(system.diagonal.size());
      for (double& v : x) v = value(rng);
      std::vector<double> cpu_ax(x.size()), gpu_ax(x.size());
      cpu::applyViscousOperator(random.problem, system, x.data(), cpu_ax.data());
      cuda::applyViscousOperator(random.problem, system, x.data(), gpu_ax.data());
      EXPECT_LE(maxRelativeDifference(gpu_ax, cpu_ax), 1e-12) << c.dim << "D axis " << axis;
    }
  }
}

TEST_F(ViscosityGpu, SolveMatchesTheCpu) {
  unsigned seed = 21;
  cuda::ViscositySolverCuda gpu_solver;  // reused across shapes: buffers are resized
  for (const Case& c : kCases) {
    const RandomProblem random(c.dim, c.nx, c.ny, c.nz, seed++);
    ViscositySettings settings;
    settings.tolerance = 1e-10;
    settings.max_iterations = 2000;
    RandomProblem cpu_copy = random, gpu_copy = random;
    MacView cpu_u{random.problem.shape, {nullptr, nullptr, nullptr}}, gpu_u = cpu_u;
    for (int a = 0; a < c.dim; ++a) {
      cpu_u.u[a] = cpu_copy.u[a].data();
      gpu_u.u[a] = gpu_copy.u[a].data();
    }
    cpu::ViscositySolverCpu cpu_solver;
    const ViscosityResult cpu_result = cpu_solver.solve(random.problem, cpu_u, kDt, settings);
    const ViscosityResult gpu_result = gpu_solver.solve(random.problem, gpu_u, kDt, settings);
    ASSERT_EQ(cpu_result.components, c.dim);
    ASSERT_EQ(gpu_result.components, c.dim);
    for (int a = 0; a < c.dim; ++a) {
      EXPECT_TRUE(cpu_result.component[a].converged);
      EXPECT_TRUE(gpu_result.component[a].converged);
      EXPECT_LE(gpu_result.component[a].relative_residual, settings.tolerance);
      std::vector<double> cpu_v(cpu_copy.u[a].begin(), cpu_copy.u[a].end());
      std::vector<double> gpu_v(gpu_copy.u[a].begin(), gpu_copy.u[a].end());
      EXPECT_LE(maxRelativeDifference(gpu_v, cpu_v), 1e-5)
          << c.dim << "D component " << a << ": iterations cpu "
          << cpu_result.component[a].iterations << ", gpu " << gpu_result.component[a].iterations;
      std::printf("%dD %dx%dx%d component %d: iterations cpu %d gpu %d, max rel diff %.2e\n", c.dim,
                  c.nx, c.ny, c.nz, a, cpu_result.component[a].iterations,
                  gpu_result.component[a].iterations, maxRelativeDifference(gpu_v, cpu_v));
    }
    EXPECT_GT(gpu_solver.deviceBytes(), 0u);
  }
}

TEST_F(ViscosityGpu, TooLittleDeviceMemoryIsAClearError) {
  // 1200³ cells (1.7e9 faces per component, under the kernels' 2^31 limit that checkProblem
  // enforces first) need about 207 GB of device memory: more than an H100 or H200 holds; the
  // message names the bytes needed and available. The arrays of `huge` still point at the 4³
  // problem's: reserve() throws before anything is uploaded.
  RandomProblem small(3, 4, 4, 4, 3);
  ViscosityProblem huge = small.problem;
  huge.shape.n[0] = huge.shape.n[1] = huge.shape.n[2] = 1200;
  cuda::ViscositySolverCuda solver;
  MacView u{huge.shape, {nullptr, nullptr, nullptr}};
  try {
    solver.solve(huge, u, kDt, ViscositySettings{});
    FAIL() << "expected an out-of-memory error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("bytes of device memory"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace bubblesim
