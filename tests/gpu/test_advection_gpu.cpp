// CUDA advection (cuda/advection.h) against its CPU twin (cpu/flow/advection.h) on random
// velocity fields of 2D and 3D grids with odd sizes: both schemes, velocity self-advection, cell
// scalars and velocity sampling. Displacements reach 2 cells per step (dt*|u|/dx <= 2), so
// departure points span several cells and many hit the domain clamp. Skips without a GPU.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "cpu/flow/advection.h"
#include "cuda/advection.h"
#include "cuda/device_query.h"

namespace bubblesim {
namespace {

constexpr double kTolerance = 1e-5;  // max |gpu - cpu| / max |cpu|

class AdvectionGpu : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string why;
    if (cuda::deviceCount(&why) == 0) GTEST_SKIP() << "no CUDA device: " << why;
  }
};

GridShape makeShape(int dim, int nx, int ny, int nz) {
  GridShape shape;
  shape.dim = dim;
  shape.n[0] = nx;
  shape.n[1] = ny;
  shape.n[2] = dim == 3 ? nz : 1;
  shape.dx = 0.05;
  shape.origin[0] = -0.7;
  shape.origin[1] = 0.3;
  shape.origin[2] = 1.1;
  return shape;
}

// dt * |u| / dx is uniform in [-2, 2] for the time step below.
constexpr double kDt = 0.025;
constexpr double kMaxSpeed = 2.0 * 0.05 / kDt;

struct RandomVelocity {
  GridShape shape;
  std::vector<float> u[3];

  RandomVelocity(const GridShape& s, unsigned seed) : shape(s) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> speed(static_cast<float>(-kMaxSpeed),
                                                static_cast<float>(kMaxSpeed));
    for (int a = 0; a < s.dim; ++a) {
      u[a].resize(s.faceCount(a));
      for (float& v : u[a]) v = speed(rng);
    }
  }
  ConstMacView view() const {
    ConstMacView v;
    v.shape = shape;
    for (int a = 0; a < shape.dim; ++a) v.u[a] = u[a].data();
    return v;
  }
};

struct MacOutput {
  GridShape shape;
  std::vector<float> u[3];

  explicit MacOutput(const GridShape& s) : shape(s) {
    for (int a = 0; a < s.dim; ++a) u[a].assign(s.faceCount(a), 0.0f);
  }
  MacView view() {
    MacView v;
    v.shape = shape;
    for (int a = 0; a < shape.dim; ++a) v.u[a] = u[a].data();
    return v;
  }
};

double relativeError(const std::vector<float>& gpu, const std::vector<float>& cpu) {
  double diff = 0.0, scale = 0.0;
  for (std::size_t i = 0; i < cpu.size(); ++i) {
    diff = std::max(diff, std::abs(static_cast<double>(gpu[i]) - cpu[i]));
    scale = std::max(scale, std::abs(static_cast<double>(cpu[i])));
  }
  return scale > 0.0 ? diff / scale : diff;
}

const char* name(AdvectionScheme scheme) {
  return scheme == AdvectionScheme::kMacCormack ? "MacCormack" : "semi-Lagrangian";
}

void expectVelocityTwins(cuda::AdvectionWorkspace& workspace, const GridShape& shape,
                         unsigned seed) {
  const RandomVelocity in(shape, seed);
  // Random first-order cells (MacCormack's fallback next to density jumps), and none.
  std::mt19937 rng(seed + 2);
  std::vector<unsigned char> flags(shape.cellCount());
  for (unsigned char& f : flags) f = rng() % 4 == 0 ? 1 : 0;
  for (AdvectionScheme scheme : {AdvectionScheme::kSemiLagrangian, AdvectionScheme::kMacCormack}) {
    for (double dt : {kDt, -kDt}) {
      for (const unsigned char* first_order : {static_cast<const unsigned char*>(nullptr),
                                               static_cast<const unsigned char*>(flags.data())}) {
        MacOutput cpu_out(shape), gpu_out(shape);
        cpu::advectVelocity(in.view(), cpu_out.view(), dt, scheme, first_order);
        workspace.advectVelocity(in.view(), gpu_out.view(), dt, scheme, first_order);
        for (int a = 0; a < shape.dim; ++a)
          EXPECT_LE(relativeError(gpu_out.u[a], cpu_out.u[a]), kTolerance)
              << name(scheme) << " dim " << shape.dim << " component " << a << " dt " << dt
              << (first_order ? " with first-order cells" : "");
      }
    }
  }
}

void expectScalarTwins(cuda::AdvectionWorkspace& workspace, const GridShape& shape, unsigned seed) {
  const RandomVelocity vel(shape, seed);
  std::mt19937 rng(seed + 1);
  std::uniform_real_distribution<float> value(-1.0f, 3.0f);
  std::vector<float> phi(shape.cellCount());
  for (float& v : phi) v = value(rng);
  for (AdvectionScheme scheme : {AdvectionScheme::kSemiLagrangian, AdvectionScheme::kMacCormack}) {
    std::vector<float> cpu_out(phi.size()), gpu_out(phi.size());
    cpu::advectCellScalar(vel.view(), shape, phi.data(), cpu_out.data(), kDt, scheme);
    workspace.advectCellScalar(vel.view(), shape, phi.data(), gpu_out.data(), kDt, scheme);
    EXPECT_LE(relativeError(gpu_out, cpu_out), kTolerance)
        << name(scheme) << " cell scalar, dim " << shape.dim;
  }
}

TEST_F(AdvectionGpu, VelocityMatchesCpu3D) {
  cuda::AdvectionWorkspace workspace;
  expectVelocityTwins(workspace, makeShape(3, 37, 29, 23), 11);
}

TEST_F(AdvectionGpu, VelocityMatchesCpu2D) {
  cuda::AdvectionWorkspace workspace;
  expectVelocityTwins(workspace, makeShape(2, 61, 43, 1), 12);
}

TEST_F(AdvectionGpu, CellScalarMatchesCpu3D) {
  cuda::AdvectionWorkspace workspace;
  expectScalarTwins(workspace, makeShape(3, 37, 29, 23), 13);
}

TEST_F(AdvectionGpu, CellScalarMatchesCpu2D) {
  cuda::AdvectionWorkspace workspace;
  expectScalarTwins(workspace, makeShape(2, 61, 43, 1), 14);
}

// One workspace through changing shapes and both dimensions: buffers are resized, never stale.
TEST_F(AdvectionGpu, WorkspaceFollowsShapeChanges) {
  cuda::AdvectionWorkspace workspace;
  expectVelocityTwins(workspace, makeShape(3, 37, 29, 23), 21);
  const std::size_t bytes_3d = workspace.deviceBytes();
  EXPECT_GT(bytes_3d, 0u);
  expectScalarTwins(workspace, makeShape(2, 61, 43, 1), 22);
  expectVelocityTwins(workspace, makeShape(3, 19, 31, 17), 23);
  expectScalarTwins(workspace, makeShape(3, 19, 31, 17), 24);
  EXPECT_GT(workspace.lastKernelMilliseconds(), 0.0f);
}

TEST_F(AdvectionGpu, FreeFunctionsMatchCpu) {
  const GridShape shape = makeShape(3, 21, 18, 25);
  const RandomVelocity in(shape, 31);
  MacOutput cpu_out(shape), gpu_out(shape);
  cpu::advectVelocity(in.view(), cpu_out.view(), kDt, AdvectionScheme::kMacCormack);
  cuda::advectVelocity(in.view(), gpu_out.view(), kDt, AdvectionScheme::kMacCormack);
  for (int a = 0; a < 3; ++a) EXPECT_LE(relativeError(gpu_out.u[a], cpu_out.u[a]), kTolerance);

  std::vector<float> phi(shape.cellCount()), cpu_phi(phi.size()), gpu_phi(phi.size());
  for (std::size_t i = 0; i < phi.size(); ++i) phi[i] = static_cast<float>(std::sin(0.37 * i));
  cpu::advectCellScalar(in.view(), shape, phi.data(), cpu_phi.data(), kDt,
                        AdvectionScheme::kSemiLagrangian);
  cuda::advectCellScalar(in.view(), shape, phi.data(), gpu_phi.data(), kDt,
                         AdvectionScheme::kSemiLagrangian);
  EXPECT_LE(relativeError(gpu_phi, cpu_phi), kTolerance);
}

// Device sampleVelocity (the functions inside the kernels) against the CPU one, at random points
// inside and up to two cells outside the box.
TEST_F(AdvectionGpu, SampleVelocityMatchesCpu) {
  for (int dim : {2, 3}) {
    const GridShape shape = makeShape(dim, 37, 29, 23);
    const RandomVelocity in(shape, 41 + dim);
    std::mt19937 rng(7);
    const std::size_t count = 5000;
    std::vector<double> points(3 * count), gpu(3 * count);
    for (std::size_t p = 0; p < count; ++p)
      for (int d = 0; d < 3; ++d) {
        const double extent = shape.n[d] * shape.dx;
        std::uniform_real_distribution<double> coordinate(shape.origin[d] - 2 * shape.dx,
                                                          shape.origin[d] + extent + 2 * shape.dx);
        points[3 * p + d] = coordinate(rng);
      }
    cuda::AdvectionWorkspace workspace;
    workspace.sampleVelocity(in.view(), points.data(), count, gpu.data());
    double diff = 0.0;
    for (std::size_t p = 0; p < count; ++p) {
      const std::array<double, 3> x = {points[3 * p], points[3 * p + 1], points[3 * p + 2]};
      const std::array<double, 3> cpu = cpu::sampleVelocity(in.view(), x);
      for (int d = 0; d < 3; ++d) diff = std::max(diff, std::abs(gpu[3 * p + d] - cpu[d]));
    }
    EXPECT_LE(diff / kMaxSpeed, kTolerance) << "dim " << dim;
  }
}

// The memory guard refuses before touching the (here tiny) host arrays.
TEST_F(AdvectionGpu, RefusesWhatDoesNotFit) {
  GridShape huge = makeShape(3, 4096, 4096, 4096);  // ~1.6 TB of velocity buffers
  std::vector<float> host(1);
  ConstMacView in;
  in.shape = huge;
  MacView out;
  out.shape = huge;
  std::vector<float> other(1);
  for (int a = 0; a < 3; ++a) {
    in.u[a] = host.data();
    out.u[a] = other.data();
  }
  cuda::AdvectionWorkspace workspace;
  try {
    workspace.advectVelocity(in, out, kDt, AdvectionScheme::kSemiLagrangian);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("bytes of device memory"), std::string::npos) << e.what();
  }
  EXPECT_EQ(workspace.deviceBytes(), 0u);
}

}  // namespace
}  // namespace bubblesim
