// \brief CUDA kernels and device buffers of cuda/advection.h: one thread per lattice point, the
// per-point arithmetic taken verbatim from core/flow/advection_kernels.h (semi-Lagrangian with a
// midpoint RK2 backtrace; MacCormack of Selle et al. 2008 with the min/max clamp).
#include "cuda/advection.h"

#include <cuda_runtime.h>

#include <initializer_list>
#include <stdexcept>
#include <string>

#include "core/flow/advection_kernels.h"
#include "core/flow/mac_interpolation.h"
#include "cuda/device_buffer.cuh"

namespace bubblesim::cuda {
namespace {

constexpr const char* kOwner = "cuda advection";

void check(cudaError_t status, const char* what) {
  checkCuda(status, kOwner, what);
}

void checkArguments(const char* reason, const char* function) {
  if (reason) throw std::invalid_argument(std::string(function) + ": " + reason);
}

// ---- kernels: thread (i,j,k) updates lattice point (i,j,k) -------------------------------------

__device__ inline bool threadPoint(const Lattice& lattice, int& i, int& j, int& k) {
  i = static_cast<int>(blockIdx.x * blockDim.x + threadIdx.x);
  j = static_cast<int>(blockIdx.y * blockDim.y + threadIdx.y);
  k = static_cast<int>(blockIdx.z * blockDim.z + threadIdx.z);
  return i < lattice.size[0] && j < lattice.size[1] && k < lattice.size[2];
}

__global__ void semiLagrangianKernel(ConstMacView velocity, Lattice phi, float* out, double cfl) {
  int i, j, k;
  if (!threadPoint(phi, i, j, k)) return;
  double g[3];
  latticePoint(phi, i, j, k, g);
  out[latticeLinear(phi, i, j, k)] = semiLagrangianValue(velocity, phi, g, cfl);
}

// first_order_cells (velocity faces normal to `axis` only; null for cell scalars): see
// macCormackFaceValue.
__global__ void macCormackKernel(ConstMacView velocity, Lattice phi, Lattice forward, float* out,
                                 double cfl, const unsigned char* first_order_cells, int axis) {
  int i, j, k;
  if (!threadPoint(phi, i, j, k)) return;
  double g[3];
  latticePoint(phi, i, j, k, g);
  const std::size_t index = latticeLinear(phi, i, j, k);
  out[index] = macCormackFaceValue(velocity, phi, forward, index, g, cfl, first_order_cells, axis);
}

__global__ void sampleVelocityKernel(ConstMacView velocity, const double* points, std::size_t count,
                                     double* velocities) {
  const std::size_t p = static_cast<std::size_t>(blockIdx.x) * blockDim.x + threadIdx.x;
  if (p >= count) return;
  const double x[3] = {points[3 * p], points[3 * p + 1], points[3 * p + 2]};
  double g[3], u[3];
  gridCoordinate(velocity.shape, x, g);
  sampleVelocityAt(velocity, g, u);
  for (int d = 0; d < 3; ++d) velocities[3 * p + d] = u[d];
}

unsigned blocksFor(int points, unsigned block) {
  return (static_cast<unsigned>(points) + block - 1) / block;
}

// 32 threads along x (coalesced rows), a small y/z tile for reuse of the gathered neighbours.
void launchSemiLagrangian(const ConstMacView& velocity, const Lattice& phi, float* out,
                          double cfl) {
  const dim3 block = phi.size[2] > 1 ? dim3(32, 4, 2) : dim3(32, 8, 1);
  const dim3 grid(blocksFor(phi.size[0], block.x), blocksFor(phi.size[1], block.y),
                  blocksFor(phi.size[2], block.z));
  semiLagrangianKernel<<<grid, block>>>(velocity, phi, out, cfl);
  check(cudaGetLastError(), "semiLagrangianKernel launch");
}

void launchMacCormack(const ConstMacView& velocity, const Lattice& phi, const Lattice& forward,
                      float* out, double cfl, const unsigned char* first_order_cells = nullptr,
                      int axis = 0) {
  const dim3 block = phi.size[2] > 1 ? dim3(32, 4, 2) : dim3(32, 8, 1);
  const dim3 grid(blocksFor(phi.size[0], block.x), blocksFor(phi.size[1], block.y),
                  blocksFor(phi.size[2], block.z));
  macCormackKernel<<<grid, block>>>(velocity, phi, forward, out, cfl, first_order_cells, axis);
  check(cudaGetLastError(), "macCormackKernel launch");
}

std::size_t faceBytes(const GridShape& shape, int axis) {
  return shape.faceCount(axis) * sizeof(float);
}

}  // namespace

struct AdvectionWorkspace::Buffers {
  DeviceBuffer velocity[3];  // the input velocity, also the carrier of scalars
  DeviceBuffer result[3];
  DeviceBuffer forward[3];   // MacCormack's phi^
  DeviceBuffer first_order;  // the cells where MacCormack falls back to semi-Lagrangian
  DeviceBuffer scalar_in, scalar_out, scalar_forward;
  DeviceBuffer points, samples;
  cudaEvent_t start = nullptr, stop = nullptr;
  float kernel_ms = 0.0f;

  ~Buffers() {
    if (start) cudaEventDestroy(start);
    if (stop) cudaEventDestroy(stop);
  }

  std::size_t bytes() const {
    std::size_t n = scalar_in.bytes() + scalar_out.bytes() + scalar_forward.bytes() +
                    points.bytes() + samples.bytes() + first_order.bytes();
    for (int a = 0; a < 3; ++a) n += velocity[a].bytes() + result[a].bytes() + forward[a].bytes();
    return n;
  }

  // Uploads the velocity and returns the device view of it.
  ConstMacView uploadVelocity(const ConstMacView& in) {
    ConstMacView device{in.shape, {nullptr, nullptr, nullptr}};
    for (int a = 0; a < in.shape.dim; ++a) {
      upload(velocity[a], in.u[a], faceBytes(in.shape, a));
      device.u[a] = velocity[a].as<float>();
    }
    return device;
  }

  void startTimer() {
    if (!start) check(cudaEventCreate(&start), "cudaEventCreate");
    if (!stop) check(cudaEventCreate(&stop), "cudaEventCreate");
    check(cudaEventRecord(start), "cudaEventRecord");
  }
  void stopTimer() {
    check(cudaEventRecord(stop), "cudaEventRecord");
    check(cudaEventSynchronize(stop), "cudaEventSynchronize (advection kernels)");
    check(cudaEventElapsedTime(&kernel_ms, start, stop), "cudaEventElapsedTime");
  }
};

AdvectionWorkspace::AdvectionWorkspace() : buffers_(std::make_unique<Buffers>()) {}
AdvectionWorkspace::~AdvectionWorkspace() = default;

float AdvectionWorkspace::lastKernelMilliseconds() const {
  return buffers_->kernel_ms;
}
std::size_t AdvectionWorkspace::deviceBytes() const {
  return buffers_->bytes();
}

void AdvectionWorkspace::advectVelocity(const ConstMacView& in, const MacView& out, double dt,
                                        AdvectionScheme scheme,
                                        const unsigned char* first_order_cells) {
  checkArguments(invalidVelocityAdvectionReason(in, out), "cuda::advectVelocity");
  const GridShape& shape = in.shape;
  const bool mac_cormack = scheme == AdvectionScheme::kMacCormack;
  const bool flagged = mac_cormack && first_order_cells != nullptr;
  Buffers& b = *buffers_;
  std::size_t bytes[3] = {0, 0, 0};
  for (int a = 0; a < shape.dim; ++a) bytes[a] = faceBytes(shape, a);
  const std::size_t forward_bytes[3] = {mac_cormack ? bytes[0] : b.forward[0].bytes(),
                                        mac_cormack ? bytes[1] : b.forward[1].bytes(),
                                        mac_cormack ? bytes[2] : b.forward[2].bytes()};
  reserve(kOwner, {{&b.velocity[0], bytes[0]},
                   {&b.velocity[1], bytes[1]},
                   {&b.velocity[2], bytes[2]},
                   {&b.result[0], bytes[0]},
                   {&b.result[1], bytes[1]},
                   {&b.result[2], bytes[2]},
                   {&b.forward[0], forward_bytes[0]},
                   {&b.forward[1], forward_bytes[1]},
                   {&b.forward[2], forward_bytes[2]},
                   {&b.first_order, flagged ? shape.cellCount() : b.first_order.bytes()}});

  const ConstMacView velocity = b.uploadVelocity(in);
  if (flagged) upload(b.first_order, first_order_cells, shape.cellCount());
  const unsigned char* device_flags = flagged ? b.first_order.as<unsigned char>() : nullptr;
  const double cfl = dt / shape.dx;
  b.startTimer();
  if (!mac_cormack) {
    for (int a = 0; a < shape.dim; ++a)
      launchSemiLagrangian(velocity, faceLattice(shape, a, velocity.u[a]), b.result[a].as<float>(),
                           cfl);
  } else {
    for (int a = 0; a < shape.dim; ++a)
      launchSemiLagrangian(velocity, faceLattice(shape, a, velocity.u[a]), b.forward[a].as<float>(),
                           cfl);
    for (int a = 0; a < shape.dim; ++a)
      launchMacCormack(velocity, faceLattice(shape, a, velocity.u[a]),
                       faceLattice(shape, a, b.forward[a].as<float>()), b.result[a].as<float>(),
                       cfl, device_flags, a);
  }
  b.stopTimer();
  for (int a = 0; a < shape.dim; ++a) download(out.u[a], b.result[a], bytes[a]);
}

void AdvectionWorkspace::advectCellScalar(const ConstMacView& vel, const GridShape& shape,
                                          const float* phi_in, float* phi_out, double dt,
                                          AdvectionScheme scheme) {
  checkArguments(invalidScalarAdvectionReason(vel, shape, phi_in, phi_out),
                 "cuda::advectCellScalar");
  const bool mac_cormack = scheme == AdvectionScheme::kMacCormack;
  Buffers& b = *buffers_;
  std::size_t bytes[3] = {0, 0, 0};
  for (int a = 0; a < shape.dim; ++a) bytes[a] = faceBytes(shape, a);
  const std::size_t cell_bytes = shape.cellCount() * sizeof(float);
  reserve(kOwner, {{&b.velocity[0], bytes[0]},
                   {&b.velocity[1], bytes[1]},
                   {&b.velocity[2], bytes[2]},
                   {&b.scalar_in, cell_bytes},
                   {&b.scalar_out, cell_bytes},
                   {&b.scalar_forward, mac_cormack ? cell_bytes : b.scalar_forward.bytes()}});

  const ConstMacView velocity = b.uploadVelocity(vel);
  upload(b.scalar_in, phi_in, cell_bytes);
  const double cfl = dt / shape.dx;
  const Lattice phi = cellLattice(shape, b.scalar_in.as<float>());
  b.startTimer();
  if (!mac_cormack) {
    launchSemiLagrangian(velocity, phi, b.scalar_out.as<float>(), cfl);
  } else {
    launchSemiLagrangian(velocity, phi, b.scalar_forward.as<float>(), cfl);
    launchMacCormack(velocity, phi, cellLattice(shape, b.scalar_forward.as<float>()),
                     b.scalar_out.as<float>(), cfl);
  }
  b.stopTimer();
  download(phi_out, b.scalar_out, cell_bytes);
}

void AdvectionWorkspace::sampleVelocity(const ConstMacView& in, const double* points,
                                        std::size_t count, double* velocities) {
  checkArguments(invalidVelocityReason(in), "cuda::sampleVelocity");
  if (count == 0) return;
  if (points == nullptr || velocities == nullptr)
    throw std::invalid_argument("cuda::sampleVelocity: points or velocities is null");
  Buffers& b = *buffers_;
  std::size_t bytes[3] = {0, 0, 0};
  for (int a = 0; a < in.shape.dim; ++a) bytes[a] = faceBytes(in.shape, a);
  const std::size_t point_bytes = 3 * count * sizeof(double);
  reserve(kOwner, {{&b.velocity[0], bytes[0]},
                   {&b.velocity[1], bytes[1]},
                   {&b.velocity[2], bytes[2]},
                   {&b.points, point_bytes},
                   {&b.samples, point_bytes}});
  const ConstMacView velocity = b.uploadVelocity(in);
  upload(b.points, points, point_bytes);
  const unsigned block = 256;
  const std::size_t blocks = (count + block - 1) / block;
  if (blocks > 0x7fffffffu) throw std::invalid_argument("cuda::sampleVelocity: too many points");
  sampleVelocityKernel<<<static_cast<unsigned>(blocks), block>>>(velocity, b.points.as<double>(),
                                                                 count, b.samples.as<double>());
  check(cudaGetLastError(), "sampleVelocityKernel launch");
  download(velocities, b.samples, point_bytes);
}

AdvectionWorkspace& defaultAdvectionWorkspace() {
  static AdvectionWorkspace workspace;
  return workspace;
}

void advectVelocity(const ConstMacView& in, const MacView& out, double dt, AdvectionScheme scheme,
                    const unsigned char* first_order_cells) {
  defaultAdvectionWorkspace().advectVelocity(in, out, dt, scheme, first_order_cells);
}

void advectCellScalar(const ConstMacView& vel, const GridShape& shape, const float* phi_in,
                      float* phi_out, double dt, AdvectionScheme scheme) {
  defaultAdvectionWorkspace().advectCellScalar(vel, shape, phi_in, phi_out, dt, scheme);
}

}  // namespace bubblesim::cuda
