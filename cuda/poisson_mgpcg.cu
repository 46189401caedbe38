// \brief MGPCG for the variable-coefficient Poisson problem, CUDA backend (the method is
// described in cpu/flow/poisson_mgpcg.h). Every float and double expression mirrors
// cpu/flow/poisson_mgpcg.cpp term by term and in the same order; float and double products go
// through __fmul_rn / __dmul_rn, which nvcc never contracts into a fused multiply-add (the CPU
// build forms none), and division is IEEE (no fast math), so the stencil kernels round exactly as
// the CPU does.
#include "cuda/poisson_mgpcg.h"

#include <cuda_runtime.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "cuda/device_sum.cuh"

namespace bubblesim::cuda {
namespace {

// As in cpu/flow/poisson_mgpcg.cpp.
// A failed true-residual check restarts CG from the true residual and checks again once the
// recursive one is down to kRecheckFraction times it; CG stops instead when the true residual did
// not at least halve since the previous check (a round-off floor is reached: with the iterate in
// double that takes a degenerate problem, e.g. a tolerance near double precision).
constexpr double kRestartProgress = 0.5;
constexpr double kRecheckFraction = 0.1;

constexpr int kBlock = kSumBlock;    // threads per block of the cell and face kernels
constexpr int kCoarsestBlock = 256;  // the one block that solves the coarsest level

// Device scalars of the CG recurrences, read back together once per iteration.
enum Slot { kActiveCells, kOpenFaces, kSum, kBB, kRR, kDQ, kRZ0, kRZ1, kSlotCount };

void check(cudaError_t status, const char* call) {
  if (status != cudaSuccess)
    throw std::runtime_error(std::string("MGPCG (CUDA): ") + call +
                             " failed: " + cudaGetErrorString(status));
}
#define BUBBLESIM_CUDA_CHECK(call) check((call), #call)

void checkLaunch(const char* kernel) {
  check(cudaGetLastError(), kernel);
}

unsigned blocksFor(std::size_t count) {
  return static_cast<unsigned>((count + kBlock - 1) / kBlock);
}

void checkProblem(const PoissonProblem& problem) {
  const GridShape& s = problem.shape;
  if (s.dim != 2 && s.dim != 3) throw std::invalid_argument("Poisson problem: dim must be 2 or 3");
  if (s.n[0] < 1 || s.n[1] < 1 || s.n[2] < 1 || (s.dim == 2 && s.n[2] != 1))
    throw std::invalid_argument("Poisson problem: bad resolution (n[2] must be 1 in 2D)");
  if (!(s.dx > 0)) throw std::invalid_argument("Poisson problem: dx must be positive");
  for (int a = 0; a < s.dim; ++a) {
    if (!problem.face_weight[a])
      throw std::invalid_argument("Poisson problem: missing face weights of axis " +
                                  std::to_string(a));
    // The kernels index with 32-bit unsigned integers.
    if (s.faceCount(a) >= (std::size_t{1} << 31))
      throw std::invalid_argument("Poisson problem: more than 2^31 faces for the CUDA solver");
  }
}

// ---- device memory ----

std::size_t alignedBytes(std::size_t bytes) {
  return (bytes + 255) & ~std::size_t{255};
}

// Counts what carving a layout takes, so that it is allocated (and checked) at once.
class ArenaPlanner {
 public:
  template <class T>
  T* take(std::size_t count) {
    bytes_ += alignedBytes(count * sizeof(T));
    return nullptr;
  }
  std::size_t bytes() const { return bytes_; }

 private:
  std::size_t bytes_ = 0;
};

// One device allocation, carved in the order of the planner's pass.
class DeviceArena {
 public:
  explicit DeviceArena(std::size_t bytes) : bytes_(bytes) {
    std::size_t free_bytes = 0, total_bytes = 0;
    BUBBLESIM_CUDA_CHECK(cudaMemGetInfo(&free_bytes, &total_bytes));
    if (bytes > free_bytes)
      throw std::runtime_error("MGPCG (CUDA): needs " + std::to_string(bytes) +
                               " bytes of device memory, " + std::to_string(free_bytes) +
                               " available");
    BUBBLESIM_CUDA_CHECK(cudaMalloc(&base_, std::max<std::size_t>(bytes, 1)));
  }
  ~DeviceArena() { cudaFree(base_); }
  DeviceArena(const DeviceArena&) = delete;
  DeviceArena& operator=(const DeviceArena&) = delete;

  template <class T>
  T* take(std::size_t count) {
    const std::size_t bytes = alignedBytes(count * sizeof(T));
    if (used_ + bytes > bytes_) throw std::logic_error("MGPCG (CUDA): arena layout mismatch");
    T* p = reinterpret_cast<T*>(static_cast<char*>(base_) + used_);
    used_ += bytes;
    return p;
  }
  std::size_t bytes() const { return bytes_; }

 private:
  void* base_ = nullptr;
  std::size_t bytes_ = 0;
  std::size_t used_ = 0;
};

template <class T>
void upload(T* device, const T* host, std::size_t count) {
  BUBBLESIM_CUDA_CHECK(cudaMemcpy(device, host, count * sizeof(T), cudaMemcpyHostToDevice));
}

template <class T>
void download(T* host, const T* device, std::size_t count) {
  BUBBLESIM_CUDA_CHECK(cudaMemcpy(host, device, count * sizeof(T), cudaMemcpyDeviceToHost));
}

// ---- per-cell arithmetic (mirrors the CPU's) ----

// A level as the kernels see it.
struct LevelArgs {
  unsigned n0, n1, n2;
  const float* w0;
  const float* w1;
  const float* w2;
  float h2;        // dx^2
  float inv_h2;    // 1 / dx^2
  double inv_h2d;  // 1 / dx^2 in double, for the double operator (true residual)
};

__device__ __forceinline__ void decodeCell(const LevelArgs& L, unsigned c, unsigned& i, unsigned& j,
                                           unsigned& k) {
  i = c % L.n0;
  const unsigned row = c / L.n0;
  j = row % L.n1;
  k = row / L.n1;
}

// The faces of a cell in the order x-low, x-high, y-low, y-high, z-low, z-high: their weights
// and the values across them (0 outside the domain); T: float, or double for the iterate.
template <int D, class T = float>
struct Neighbourhood {
  float w[2 * D];
  T across[2 * D];
};

// Products that nvcc never contracts into a fused multiply-add.
__device__ __forceinline__ float mulRn(float a, float b) {
  return __fmul_rn(a, b);
}
__device__ __forceinline__ double mulRn(double a, double b) {
  return __dmul_rn(a, b);
}

template <int D>
__device__ __forceinline__ void gatherWeights(const LevelArgs& L, unsigned i, unsigned j,
                                              unsigned k, unsigned c, float* w) {
  const unsigned fx = i + (L.n0 + 1) * (j + L.n1 * k);
  const unsigned fy = i + L.n0 * (j + (L.n1 + 1) * k);
  w[0] = L.w0[fx];
  w[1] = L.w0[fx + 1];
  w[2] = L.w1[fy];
  w[3] = L.w1[fy + L.n0];
  if constexpr (D == 3) {
    w[4] = L.w2[c];
    w[5] = L.w2[c + L.n0 * L.n1];
  }
}

template <int D, class T>
__device__ __forceinline__ Neighbourhood<D, T> gather(const LevelArgs& L, const T* x, unsigned i,
                                                      unsigned j, unsigned k, unsigned c) {
  const T zero = 0;
  Neighbourhood<D, T> h;
  gatherWeights<D>(L, i, j, k, c, h.w);
  h.across[0] = i > 0 ? x[c - 1] : zero;
  h.across[1] = i + 1 < L.n0 ? x[c + 1] : zero;
  h.across[2] = j > 0 ? x[c - L.n0] : zero;
  h.across[3] = j + 1 < L.n1 ? x[c + L.n0] : zero;
  if constexpr (D == 3) {
    const unsigned sz = L.n0 * L.n1;
    h.across[4] = k > 0 ? x[c - sz] : zero;
    h.across[5] = k + 1 < L.n2 ? x[c + sz] : zero;
  }
  return h;
}

template <int D, class T>
__device__ __forceinline__ T faceFluxSum(const Neighbourhood<D, T>& h, T xc) {
  T sum = 0;
#pragma unroll
  for (int f = 0; f < 2 * D; ++f) sum = sum + mulRn(static_cast<T>(h.w[f]), xc - h.across[f]);
  return sum;
}

// b_c - (A x)_c in double from double x: the true residual.
template <int D>
__device__ __forceinline__ double trueResidualAt(const LevelArgs& L, const float* b,
                                                 const double* x, unsigned i, unsigned j,
                                                 unsigned k, unsigned c) {
  return static_cast<double>(b[c]) -
         __dmul_rn(faceFluxSum(gather<D>(L, x, i, j, k, c), x[c]), L.inv_h2d);
}

template <int D>
__device__ __forceinline__ float activeResidual(const Neighbourhood<D>& h, float bc, float xc,
                                                float inv_h2) {
  float weight_sum = 0.0f;
#pragma unroll
  for (int f = 0; f < 2 * D; ++f) weight_sum = weight_sum + h.w[f];
  return weight_sum > 0.0f ? bc - __fmul_rn(faceFluxSum(h, xc), inv_h2) : 0.0f;
}

template <int D>
__device__ __forceinline__ float relaxedValue(const Neighbourhood<D>& h, float bc, float h2) {
  float diagonal = 0.0f, off_diagonal = 0.0f;
#pragma unroll
  for (int f = 0; f < 2 * D; ++f) {
    diagonal = diagonal + h.w[f];
    off_diagonal = off_diagonal + __fmul_rn(h.w[f], h.across[f]);
  }
  return diagonal > 0.0f ? (__fmul_rn(bc, h2) + off_diagonal) / diagonal : 0.0f;
}

template <int D>
__device__ __forceinline__ float cellWeightSum(const LevelArgs& L, unsigned i, unsigned j,
                                               unsigned k, unsigned c) {
  float w[2 * D];
  gatherWeights<D>(L, i, j, k, c, w);
  float sum = 0.0f;
#pragma unroll
  for (int f = 0; f < 2 * D; ++f) sum = sum + w[f];
  return sum;
}

// ---- the reduction terms of the CG ----

template <int D>
struct MaskIsolatedCells {  // b = p = 0 on isolated cells; counts the active ones
  LevelArgs L;
  float* b;
  double* x;
  __device__ double operator()(unsigned c) const {
    unsigned i, j, k;
    decodeCell(L, c, i, j, k);
    const bool active = cellWeightSum<D>(L, i, j, k, c) > 0.0f;
    b[c] = active ? b[c] : 0.0f;
    x[c] = active ? x[c] : 0.0;
    return active ? 1.0 : 0.0;
  }
};

template <int D>
struct OpenDomainFaces {  // the cell's faces on the domain boundary with w > 0
  LevelArgs L;
  __device__ double operator()(unsigned c) const {
    unsigned cell[3];
    decodeCell(L, c, cell[0], cell[1], cell[2]);
    float w[2 * D];
    gatherWeights<D>(L, cell[0], cell[1], cell[2], c, w);
    const unsigned n[3] = {L.n0, L.n1, L.n2};
    double count = 0.0;
    for (int a = 0; a < D; ++a) {
      if (cell[a] == 0 && w[2 * a] > 0.0f) count += 1.0;
      if (cell[a] == n[a] - 1 && w[2 * a + 1] > 0.0f) count += 1.0;
    }
    return count;
  }
};

template <class T>
struct Sum {
  const T* u;
  __device__ double operator()(unsigned c) const { return static_cast<double>(u[c]); }
};

struct Dot {
  const float* u;
  const float* w;
  __device__ double operator()(unsigned c) const {
    return static_cast<double>(u[c]) * static_cast<double>(w[c]);
  }
};

template <int D>
struct Residual {  // r = b - A x in double, stored rounded to float; ||b - A x||^2 in double
  LevelArgs L;
  const float* b;
  const double* x;
  float* r;
  __device__ double operator()(unsigned c) const {
    unsigned i, j, k;
    decodeCell(L, c, i, j, k);
    const double rc = trueResidualAt<D>(L, b, x, i, j, k, c);
    r[c] = static_cast<float>(rc);
    return __dmul_rn(rc, rc);
  }
};

template <int D>
struct ApplyOperatorDot {  // q = A d; d.q
  LevelArgs L;
  const float* d;
  float* q;
  __device__ double operator()(unsigned c) const {
    unsigned i, j, k;
    decodeCell(L, c, i, j, k);
    const float qc = __fmul_rn(faceFluxSum(gather<D>(L, d, i, j, k, c), d[c]), L.inv_h2);
    q[c] = qc;
    return static_cast<double>(d[c]) * static_cast<double>(qc);
  }
};

// x += alpha d in double (alpha * d is exact there), r -= alpha q in float, with alpha = rz / dq
// rounded to float (0 on breakdown); partial sums of ||r||^2.
__global__ void updateIterateKernel(unsigned count, const double* slots, int rz_slot,
                                    const float* d, const float* q, double* x, float* r,
                                    double* partials) {
  const double rz = slots[rz_slot], dq = slots[kDQ];
  const float alpha = dq > 0.0 && rz > 0.0 ? static_cast<float>(rz / dq) : 0.0f;
  double sum = 0.0;
  for (unsigned c = blockIdx.x * blockDim.x + threadIdx.x; c < count; c += gridDim.x * blockDim.x) {
    x[c] = x[c] + __dmul_rn(static_cast<double>(alpha), static_cast<double>(d[c]));
    const float rc = r[c] - __fmul_rn(alpha, q[c]);
    r[c] = rc;
    sum += static_cast<double>(rc) * static_cast<double>(rc);
  }
  blockSumToPartial(sum, partials);
}

// d = z + beta d with beta = rz_new / rz_old.
__global__ void updateDirectionKernel(unsigned count, const double* slots, int rz_new, int rz_old,
                                      const float* z, float* d) {
  const float beta = static_cast<float>(slots[rz_new] / slots[rz_old]);
  const unsigned c = blockIdx.x * blockDim.x + threadIdx.x;
  if (c < count) d[c] = z[c] + __fmul_rn(beta, d[c]);
}

// u -= mean on the active cells, mean = slots[kSum] / slots[kActiveCells] rounded to T.
template <int D, class T>
__global__ void subtractMeanKernel(LevelArgs L, const double* slots, T* u) {
  const T mean = static_cast<T>(slots[kSum] / slots[kActiveCells]);
  const unsigned c = blockIdx.x * blockDim.x + threadIdx.x;
  if (c >= L.n0 * L.n1 * L.n2) return;
  unsigned i, j, k;
  decodeCell(L, c, i, j, k);
  if (cellWeightSum<D>(L, i, j, k, c) > 0.0f) u[c] = u[c] - mean;
}

// ---- the multigrid kernels ----

template <int D>
__global__ void applyOperatorKernel(LevelArgs L, const float* x, float* ax) {
  const unsigned c = blockIdx.x * blockDim.x + threadIdx.x;
  if (c >= L.n0 * L.n1 * L.n2) return;
  unsigned i, j, k;
  decodeCell(L, c, i, j, k);
  ax[c] = __fmul_rn(faceFluxSum(gather<D>(L, x, i, j, k, c), x[c]), L.inv_h2);
}

template <int D>
__global__ void applyOperatorKernel(LevelArgs L, const double* x, double* ax) {
  const unsigned c = blockIdx.x * blockDim.x + threadIdx.x;
  if (c >= L.n0 * L.n1 * L.n2) return;
  unsigned i, j, k;
  decodeCell(L, c, i, j, k);
  ax[c] = __dmul_rn(faceFluxSum(gather<D>(L, x, i, j, k, c), x[c]), L.inv_h2d);
}

// One thread per cell of the colour: ceil(n0/2) threads per row of cells.
template <int D>
__global__ void relaxColourKernel(LevelArgs L, const float* b, float* x, unsigned colour) {
  const unsigned half = (L.n0 + 1) / 2;
  const unsigned t = blockIdx.x * blockDim.x + threadIdx.x;
  if (t >= half * L.n1 * L.n2) return;
  const unsigned row = t / half;
  const unsigned j = row % L.n1, k = row / L.n1;
  const unsigned i = 2 * (t % half) + ((j + k + colour) & 1u);
  if (i >= L.n0) return;
  const unsigned c = row * L.n0 + i;
  x[c] = relaxedValue(gather<D>(L, x, i, j, k, c), b[c], L.h2);
}

// The coarsest level in one block: x = 0, then red, then kCoarsestSweeps (black, red) pairs.
template <int D>
__device__ void relaxColourInBlock(const LevelArgs& L, const float* b, float* x, unsigned colour) {
  const unsigned cells = L.n0 * L.n1 * L.n2;
  for (unsigned c = threadIdx.x; c < cells; c += blockDim.x) {
    unsigned i, j, k;
    decodeCell(L, c, i, j, k);
    if (((i + j + k) & 1u) == colour) x[c] = relaxedValue(gather<D>(L, x, i, j, k, c), b[c], L.h2);
  }
  __syncthreads();
}

template <int D>
__global__ void coarsestSolveKernel(LevelArgs L, const float* b, float* x) {
  const unsigned cells = L.n0 * L.n1 * L.n2;
  for (unsigned c = threadIdx.x; c < cells; c += blockDim.x) x[c] = 0.0f;
  __syncthreads();
  relaxColourInBlock<D>(L, b, x, 0);
  for (int s = 0; s < kCoarsestSweeps; ++s) {
    relaxColourInBlock<D>(L, b, x, 1);
    relaxColourInBlock<D>(L, b, x, 0);
  }
}

// One thread per coarse face of `axis`: the mean of the existing fine faces it covers.
__global__ void coarsenWeightsKernel(int axis, int fine_n0, int fine_n1, int fine_n2, int coarse_n0,
                                     int coarse_n1, int coarse_n2, const float* fine_weight,
                                     float* coarse_weight) {
  const int fine_n[3] = {fine_n0, fine_n1, fine_n2};
  int face_n[3] = {coarse_n0, coarse_n1, coarse_n2};
  face_n[axis] += 1;
  const unsigned e = blockIdx.x * blockDim.x + threadIdx.x;
  if (e >= static_cast<unsigned>(face_n[0]) * face_n[1] * face_n[2]) return;
  const int face[3] = {static_cast<int>(e % face_n[0]),
                       static_cast<int>((e / face_n[0]) % face_n[1]),
                       static_cast<int>(e / face_n[0] / face_n[1])};
  const int t1 = axis == 0 ? 1 : 0, t2 = axis == 2 ? 1 : 2;
  int fine_face_n[3] = {fine_n0, fine_n1, fine_n2};
  fine_face_n[axis] += 1;
  int f[3];
  f[axis] = min(2 * face[axis], fine_n[axis]);
  float sum = 0.0f;
  int count = 0;
  for (int o2 = 0; o2 < 2; ++o2)
    for (int o1 = 0; o1 < 2; ++o1) {
      f[t1] = 2 * face[t1] + o1;
      f[t2] = 2 * face[t2] + o2;
      if (f[t1] >= fine_n[t1] || f[t2] >= fine_n[t2]) continue;
      sum = sum + fine_weight[f[0] + fine_face_n[0] * (f[1] + fine_face_n[1] * f[2])];
      ++count;
    }
  coarse_weight[e] = sum / static_cast<float>(count);
}

// One thread per coarse cell: R (b - A x), the children's residuals summed over 2^D.
template <int D>
__global__ void restrictResidualKernel(LevelArgs L, const float* b, const float* x,
                                       unsigned coarse_n0, unsigned coarse_n1, unsigned coarse_n2,
                                       float* coarse_b) {
  const unsigned cc = blockIdx.x * blockDim.x + threadIdx.x;
  if (cc >= coarse_n0 * coarse_n1 * coarse_n2) return;
  const unsigned ci = cc % coarse_n0, cj = (cc / coarse_n0) % coarse_n1,
                 ck = cc / coarse_n0 / coarse_n1;
  const float child_share = D == 3 ? 0.125f : 0.25f;
  float sum = 0.0f;
  for (unsigned k = 2 * ck; k < min(2 * ck + 2, L.n2); ++k)
    for (unsigned j = 2 * cj; j < min(2 * cj + 2, L.n1); ++j)
      for (unsigned i = 2 * ci; i < min(2 * ci + 2, L.n0); ++i) {
        const unsigned c = i + L.n0 * (j + L.n1 * k);
        sum = sum + activeResidual(gather<D>(L, x, i, j, k, c), b[c], x[c], L.inv_h2);
      }
  coarse_b[cc] = sum * child_share;
}

// One thread per fine cell: x += the value of its coarse parent.
__global__ void prolongateKernel(unsigned n0, unsigned n1, unsigned n2, unsigned coarse_n0,
                                 unsigned coarse_n1, const float* coarse_x, float* x) {
  const unsigned c = blockIdx.x * blockDim.x + threadIdx.x;
  if (c >= n0 * n1 * n2) return;
  const unsigned i = c % n0, j = (c / n0) % n1, k = c / n0 / n1;
  x[c] = x[c] + coarse_x[i / 2 + coarse_n0 * (j / 2 + coarse_n1 * (k / 2))];
}

// ---- host side: levels and launches ----

struct DeviceLevel {
  GridShape shape;
  float* weight[3] = {nullptr, nullptr, nullptr};
  float* x = nullptr;  // level 0 uses the V-cycle's z and r instead
  float* b = nullptr;

  LevelArgs args() const {
    LevelArgs a;
    a.n0 = static_cast<unsigned>(shape.n[0]);
    a.n1 = static_cast<unsigned>(shape.n[1]);
    a.n2 = static_cast<unsigned>(shape.n[2]);
    a.w0 = weight[0];
    a.w1 = weight[1];
    a.w2 = shape.dim == 3 ? weight[2] : nullptr;
    a.h2 = static_cast<float>(shape.dx * shape.dx);
    a.inv_h2 = static_cast<float>(1.0 / (shape.dx * shape.dx));
    a.inv_h2d = 1.0 / (shape.dx * shape.dx);
    return a;
  }
  unsigned cells() const { return static_cast<unsigned>(shape.cellCount()); }
};

template <class T>
void launchApplyOperator(const DeviceLevel& level, const T* x, T* ax) {
  if (level.shape.dim == 3)
    applyOperatorKernel<3><<<blocksFor(level.cells()), kBlock>>>(level.args(), x, ax);
  else
    applyOperatorKernel<2><<<blocksFor(level.cells()), kBlock>>>(level.args(), x, ax);
  checkLaunch("applyOperatorKernel");
}

void launchRelaxColour(const DeviceLevel& level, const float* b, float* x, unsigned colour) {
  const std::size_t threads =
      static_cast<std::size_t>((level.shape.n[0] + 1) / 2) * level.shape.n[1] * level.shape.n[2];
  if (level.shape.dim == 3)
    relaxColourKernel<3><<<blocksFor(threads), kBlock>>>(level.args(), b, x, colour);
  else
    relaxColourKernel<2><<<blocksFor(threads), kBlock>>>(level.args(), b, x, colour);
  checkLaunch("relaxColourKernel");
}

void launchSweep(const DeviceLevel& level, const float* b, float* x, SweepDirection direction) {
  const unsigned first = direction == SweepDirection::kForward ? 0u : 1u;
  launchRelaxColour(level, b, x, first);
  launchRelaxColour(level, b, x, 1u - first);
}

void launchCoarsestSolve(const DeviceLevel& level, const float* b, float* x) {
  if (level.shape.dim == 3)
    coarsestSolveKernel<3><<<1, kCoarsestBlock>>>(level.args(), b, x);
  else
    coarsestSolveKernel<2><<<1, kCoarsestBlock>>>(level.args(), b, x);
  checkLaunch("coarsestSolveKernel");
}

void launchCoarsenWeights(const DeviceLevel& fine, const DeviceLevel& coarse) {
  const GridShape& f = fine.shape;
  const GridShape& c = coarse.shape;
  for (int a = 0; a < f.dim; ++a) {
    coarsenWeightsKernel<<<blocksFor(c.faceCount(a)), kBlock>>>(
        a, f.n[0], f.n[1], f.n[2], c.n[0], c.n[1], c.n[2], fine.weight[a], coarse.weight[a]);
    checkLaunch("coarsenWeightsKernel");
  }
}

void launchRestrictResidual(const DeviceLevel& fine, const float* b, const float* x,
                            const GridShape& coarse, float* coarse_b) {
  const unsigned n0 = static_cast<unsigned>(coarse.n[0]), n1 = static_cast<unsigned>(coarse.n[1]),
                 n2 = static_cast<unsigned>(coarse.n[2]);
  const unsigned blocks = blocksFor(coarse.cellCount());
  if (fine.shape.dim == 3)
    restrictResidualKernel<3><<<blocks, kBlock>>>(fine.args(), b, x, n0, n1, n2, coarse_b);
  else
    restrictResidualKernel<2><<<blocks, kBlock>>>(fine.args(), b, x, n0, n1, n2, coarse_b);
  checkLaunch("restrictResidualKernel");
}

void launchProlongate(const GridShape& fine, const GridShape& coarse, const float* coarse_x,
                      float* x) {
  prolongateKernel<<<blocksFor(fine.cellCount()), kBlock>>>(
      static_cast<unsigned>(fine.n[0]), static_cast<unsigned>(fine.n[1]),
      static_cast<unsigned>(fine.n[2]), static_cast<unsigned>(coarse.n[0]),
      static_cast<unsigned>(coarse.n[1]), coarse_x, x);
  checkLaunch("prolongateKernel");
}

template <class T>
void zero(T* device, std::size_t count) {
  BUBBLESIM_CUDA_CHECK(cudaMemsetAsync(device, 0, count * sizeof(T)));
}

// The levels of the hierarchy for `fine`; level 0 holds only the fine face weights.
template <class Arena>
std::vector<DeviceLevel> carveHierarchy(const GridShape& fine, Arena& arena) {
  std::vector<DeviceLevel> levels;
  GridShape shape = fine;
  DeviceLevel finest;
  finest.shape = shape;
  for (int a = 0; a < shape.dim; ++a)
    finest.weight[a] = arena.template take<float>(shape.faceCount(a));
  levels.push_back(finest);
  while (!isCoarsestShape(shape)) {
    shape = coarsenedShape(shape);
    DeviceLevel level;
    level.shape = shape;
    for (int a = 0; a < shape.dim; ++a)
      level.weight[a] = arena.template take<float>(shape.faceCount(a));
    level.x = arena.template take<float>(shape.cellCount());
    level.b = arena.template take<float>(shape.cellCount());
    levels.push_back(level);
  }
  return levels;
}

class DeviceMultigrid {
 public:
  DeviceMultigrid() = default;
  explicit DeviceMultigrid(std::vector<DeviceLevel> levels) : levels_(std::move(levels)) {}

  const DeviceLevel& fine() const { return levels_[0]; }

  // Rebuilds the coarse weights from the fine ones (already on the device).
  void setCoefficients(double dx) {
    for (DeviceLevel& level : levels_) {
      level.shape.dx = dx;
      dx *= 2.0;
    }
    for (std::size_t l = 1; l < levels_.size(); ++l)
      launchCoarsenWeights(levels_[l - 1], levels_[l]);
  }

  void vcycle(const float* r, float* z) { cycle(0, r, z); }

 private:
  void cycle(std::size_t l, const float* b, float* x) {
    const DeviceLevel& level = levels_[l];
    if (l + 1 == levels_.size()) {
      launchCoarsestSolve(level, b, x);
      return;
    }
    zero(x, level.shape.cellCount());
    for (int s = 0; s < kSmoothingSweeps; ++s) launchSweep(level, b, x, SweepDirection::kForward);
    const DeviceLevel& coarse = levels_[l + 1];
    launchRestrictResidual(level, b, x, coarse.shape, coarse.b);
    cycle(l + 1, coarse.b, coarse.x);
    launchProlongate(level.shape, coarse.shape, coarse.x, x);
    for (int s = 0; s < kSmoothingSweeps; ++s) launchSweep(level, b, x, SweepDirection::kBackward);
  }

  std::vector<DeviceLevel> levels_;
};

// Device buffers of a fine problem's weights plus `cell_arrays` arrays of `cell_count` floats and
// arrays of doubles sized `double_counts`, in one arena (for the kernel-level functions).
struct ScratchProblem {
  ScratchProblem(const PoissonProblem& problem, int cell_arrays, std::size_t cell_count,
                 const std::vector<std::size_t>& double_counts = {})
      : arena(plannedBytes(problem.shape, cell_arrays, cell_count, double_counts)) {
    level.shape = problem.shape;
    for (int a = 0; a < problem.shape.dim; ++a) {
      level.weight[a] = arena.take<float>(problem.shape.faceCount(a));
      upload(level.weight[a], problem.face_weight[a], problem.shape.faceCount(a));
    }
    for (int i = 0; i < cell_arrays; ++i) arrays.push_back(arena.take<float>(cell_count));
    for (const std::size_t count : double_counts) doubles.push_back(arena.take<double>(count));
  }
  static std::size_t plannedBytes(const GridShape& s, int cell_arrays, std::size_t cell_count,
                                  const std::vector<std::size_t>& double_counts) {
    ArenaPlanner planner;
    for (int a = 0; a < s.dim; ++a) planner.take<float>(s.faceCount(a));
    for (int i = 0; i < cell_arrays; ++i) planner.take<float>(cell_count);
    for (const std::size_t count : double_counts) planner.take<double>(count);
    return planner.bytes();
  }
  DeviceArena arena;
  DeviceLevel level;
  std::vector<float*> arrays;
  std::vector<double*> doubles;
};

void synchronize() {
  BUBBLESIM_CUDA_CHECK(cudaDeviceSynchronize());
}

}  // namespace

void applyPoissonOperator(const PoissonProblem& problem, const float* x, float* ax) {
  checkProblem(problem);
  const std::size_t n = problem.shape.cellCount();
  ScratchProblem device(problem, 2, n);
  upload(device.arrays[0], x, n);
  launchApplyOperator(device.level, device.arrays[0], device.arrays[1]);
  synchronize();
  download(ax, device.arrays[1], n);
}

void applyPoissonOperator(const PoissonProblem& problem, const double* x, double* ax) {
  checkProblem(problem);
  const std::size_t n = problem.shape.cellCount();
  ScratchProblem device(problem, 0, n, {n, n});
  upload(device.doubles[0], x, n);
  launchApplyOperator(device.level, device.doubles[0], device.doubles[1]);
  synchronize();
  download(ax, device.doubles[1], n);
}

double trueResidual(const PoissonProblem& problem, const float* b, const double* x, float* r) {
  checkProblem(problem);
  const std::size_t n = problem.shape.cellCount();
  ScratchProblem device(problem, 2, n, {n, kMaxReductionBlocks, 1});
  upload(device.arrays[0], b, n);
  upload(device.doubles[0], x, n);
  const LevelArgs L = device.level.args();
  const unsigned cells = static_cast<unsigned>(n);
  if (problem.shape.dim == 3)
    sumInto(cells, Residual<3>{L, device.arrays[0], device.doubles[0], device.arrays[1]},
            device.doubles[1], device.doubles[2]);
  else
    sumInto(cells, Residual<2>{L, device.arrays[0], device.doubles[0], device.arrays[1]},
            device.doubles[1], device.doubles[2]);
  synchronize();
  download(r, device.arrays[1], n);
  double rr = 0.0;
  download(&rr, device.doubles[2], 1);
  return rr;
}

void smoothSweep(const PoissonProblem& problem, const float* b, float* x,
                 SweepDirection direction) {
  checkProblem(problem);
  const std::size_t n = problem.shape.cellCount();
  ScratchProblem device(problem, 2, n);
  upload(device.arrays[0], b, n);
  upload(device.arrays[1], x, n);
  launchSweep(device.level, device.arrays[0], device.arrays[1], direction);
  synchronize();
  download(x, device.arrays[1], n);
}

void coarsenFaceWeights(const PoissonProblem& fine, float* const coarse_weight[3]) {
  checkProblem(fine);
  const GridShape coarse_shape = coarsenedShape(fine.shape);
  std::size_t largest = 0;
  for (int a = 0; a < fine.shape.dim; ++a) largest = std::max(largest, coarse_shape.faceCount(a));
  ScratchProblem device(fine, fine.shape.dim, largest);
  DeviceLevel coarse;
  coarse.shape = coarse_shape;
  for (int a = 0; a < fine.shape.dim; ++a) coarse.weight[a] = device.arrays[a];
  launchCoarsenWeights(device.level, coarse);
  synchronize();
  for (int a = 0; a < fine.shape.dim; ++a)
    download(coarse_weight[a], coarse.weight[a], coarse_shape.faceCount(a));
}

void restrictResidual(const PoissonProblem& fine, const float* b, const float* x, float* coarse_b) {
  checkProblem(fine);
  const GridShape coarse = coarsenedShape(fine.shape);
  const std::size_t n = fine.shape.cellCount();
  ScratchProblem device(fine, 3, n);
  upload(device.arrays[0], b, n);
  upload(device.arrays[1], x, n);
  launchRestrictResidual(device.level, device.arrays[0], device.arrays[1], coarse,
                         device.arrays[2]);
  synchronize();
  download(coarse_b, device.arrays[2], coarse.cellCount());
}

void prolongateAndCorrect(const GridShape& fine, const float* coarse_x, float* x) {
  const GridShape coarse = coarsenedShape(fine);
  const std::size_t n = fine.cellCount(), coarse_n = coarse.cellCount();
  ArenaPlanner planner;
  planner.take<float>(n);
  planner.take<float>(coarse_n);
  DeviceArena arena(planner.bytes());
  float* device_x = arena.take<float>(n);
  float* device_coarse_x = arena.take<float>(coarse_n);
  upload(device_x, x, n);
  upload(device_coarse_x, coarse_x, coarse_n);
  launchProlongate(fine, coarse, device_coarse_x, device_x);
  synchronize();
  download(x, device_x, n);
}

void applyVCycle(const PoissonProblem& problem, const float* r, float* z) {
  checkProblem(problem);
  const GridShape& s = problem.shape;
  const std::size_t n = s.cellCount();
  ArenaPlanner planner;
  carveHierarchy(s, planner);
  planner.take<float>(n);
  planner.take<float>(n);
  DeviceArena arena(planner.bytes());
  DeviceMultigrid multigrid(carveHierarchy(s, arena));
  float* device_r = arena.take<float>(n);
  float* device_z = arena.take<float>(n);
  for (int a = 0; a < s.dim; ++a)
    upload(multigrid.fine().weight[a], problem.face_weight[a], s.faceCount(a));
  upload(device_r, r, n);
  multigrid.setCoefficients(s.dx);
  multigrid.vcycle(device_r, device_z);
  synchronize();
  download(z, device_z, n);
}

// ---- the solver ----

struct MgpcgSolverCuda::Workspace {
  explicit Workspace(const GridShape& shape) : arena(plannedBytes(shape)), shape_(shape) {
    carve(shape, arena);
    BUBBLESIM_CUDA_CHECK(cudaEventCreate(&start));
    BUBBLESIM_CUDA_CHECK(cudaEventCreate(&stop));
  }
  ~Workspace() {
    cudaEventDestroy(start);
    cudaEventDestroy(stop);
  }
  Workspace(const Workspace&) = delete;
  Workspace& operator=(const Workspace&) = delete;

  static std::size_t plannedBytes(const GridShape& shape) {
    ArenaPlanner planner;
    Buffers unused;
    unused.carve(shape, planner);
    return planner.bytes();
  }

  bool fits(const GridShape& s) const {
    return s.dim == shape_.dim && s.n[0] == shape_.n[0] && s.n[1] == shape_.n[1] &&
           s.n[2] == shape_.n[2];
  }

  void carve(const GridShape& shape, DeviceArena& device) {
    buffers.carve(shape, device);
    multigrid = DeviceMultigrid(buffers.levels);
  }

  struct Buffers {
    std::vector<DeviceLevel> levels;
    float *b = nullptr, *r = nullptr, *z = nullptr, *d = nullptr, *q = nullptr;
    double* x = nullptr;  // the iterate (p) in double
    double* partials = nullptr;
    double* slots = nullptr;

    template <class Arena>
    void carve(const GridShape& shape, Arena& arena) {
      levels = carveHierarchy(shape, arena);
      const std::size_t n = shape.cellCount();
      b = arena.template take<float>(n);
      x = arena.template take<double>(n);
      r = arena.template take<float>(n);
      z = arena.template take<float>(n);
      d = arena.template take<float>(n);
      q = arena.template take<float>(n);
      partials = arena.template take<double>(kMaxReductionBlocks);
      slots = arena.template take<double>(kSlotCount);
    }
  };

  template <int D>
  PoissonResult runPcg(const PoissonSettings& settings);

  DeviceArena arena;
  GridShape shape_;
  Buffers buffers;
  DeviceMultigrid multigrid;
  double slots[kSlotCount] = {};
  cudaEvent_t start = nullptr, stop = nullptr;

 private:
  template <class Term>
  void sum(const Term& term, Slot slot) {
    sumInto(multigrid.fine().cells(), term, buffers.partials, buffers.slots + slot);
  }
  void readSlots() {
    BUBBLESIM_CUDA_CHECK(cudaMemcpy(slots, buffers.slots, sizeof(slots), cudaMemcpyDeviceToHost));
  }
  template <int D, class T>
  void removeMean(T* u) {
    sum(Sum<T>{u}, kSum);
    const DeviceLevel& fine = multigrid.fine();
    subtractMeanKernel<D, T><<<blocksFor(fine.cells()), kBlock>>>(fine.args(), buffers.slots, u);
    checkLaunch("subtractMeanKernel");
  }
  template <int D>
  void precondition(bool singular) {
    multigrid.vcycle(buffers.r, buffers.z);
    if (singular) removeMean<D>(buffers.z);
  }
};

// The CPU's Pcg::solve, launch for operation; the host reads the CG scalars once per iteration.
template <int D>
PoissonResult MgpcgSolverCuda::Workspace::runPcg(const PoissonSettings& settings) {
  const DeviceLevel& fine = multigrid.fine();
  const LevelArgs L = fine.args();
  const unsigned n = fine.cells();
  Buffers& v = buffers;
  sum(MaskIsolatedCells<D>{L, v.b, v.x}, kActiveCells);
  sum(OpenDomainFaces<D>{L}, kOpenFaces);
  readSlots();
  const bool singular = slots[kOpenFaces] == 0.0 && slots[kActiveCells] > 0.0;
  if (singular) {
    removeMean<D>(v.b);
    removeMean<D>(v.x);
  }
  PoissonResult result;
  sum(Dot{v.b, v.b}, kBB);
  readSlots();
  const double b_norm = std::sqrt(slots[kBB]);
  if (b_norm == 0.0) {
    zero(v.x, n);
    result.converged = true;
    return result;
  }
  const double target = settings.tolerance * b_norm;
  auto true_residual_norm = [&] {
    sum(Residual<D>{L, v.b, v.x, v.r}, kRR);
    readSlots();
    return std::sqrt(slots[kRR]);
  };
  double true_norm = true_residual_norm();
  double checked_norm = true_norm;
  bool true_norm_current = true;
  double check_below = target;  // the recursive residual norm that triggers a true check
  result.converged = true_norm <= target;
  bool restart = true;
  int rz_slot = kRZ0, rz_next_slot = kRZ1;
  while (!result.converged && result.iterations < settings.max_iterations) {
    if (restart) {
      precondition<D>(singular);
      sum(Dot{v.r, v.z}, static_cast<Slot>(rz_slot));
      BUBBLESIM_CUDA_CHECK(cudaMemcpyAsync(v.d, v.z, n * sizeof(float), cudaMemcpyDeviceToDevice));
      restart = false;
    }
    sum(ApplyOperatorDot<D>{L, v.d, v.q}, kDQ);
    const unsigned blocks = reductionBlocks(n);
    updateIterateKernel<<<blocks, kBlock>>>(n, v.slots, rz_slot, v.d, v.q, v.x, v.r, v.partials);
    checkLaunch("updateIterateKernel");
    finishSumKernel<<<1, kFinishBlock>>>(v.partials, blocks, v.slots + kRR);
    checkLaunch("finishSumKernel");
    readSlots();
    if (!(slots[kDQ] > 0.0) || !(slots[rz_slot] > 0.0)) break;  // breakdown: x, r unchanged
    ++result.iterations;
    true_norm_current = false;
    if (std::sqrt(slots[kRR]) <= check_below) {
      true_norm = true_residual_norm();
      true_norm_current = true;
      result.converged = true_norm <= target;
      if (result.converged || true_norm > kRestartProgress * checked_norm) break;
      checked_norm = true_norm;
      check_below = std::max(target, kRecheckFraction * true_norm);
      restart = true;
      continue;
    }
    precondition<D>(singular);
    sum(Dot{v.r, v.z}, static_cast<Slot>(rz_next_slot));
    updateDirectionKernel<<<blocksFor(n), kBlock>>>(n, v.slots, rz_next_slot, rz_slot, v.z, v.d);
    checkLaunch("updateDirectionKernel");
    std::swap(rz_slot, rz_next_slot);
  }
  if (singular) removeMean<D>(v.x);
  if (!true_norm_current || singular) true_norm = true_residual_norm();
  result.relative_residual = true_norm / b_norm;
  return result;
}

MgpcgSolverCuda::MgpcgSolverCuda(int device) : device_(device) {}
MgpcgSolverCuda::~MgpcgSolverCuda() = default;

std::size_t MgpcgSolverCuda::deviceBytes() const {
  return workspace_ ? workspace_->arena.bytes() : 0;
}

PoissonResult MgpcgSolverCuda::solve(const PoissonProblem& problem, const float* b, double* p,
                                     const PoissonSettings& settings) {
  checkProblem(problem);
  const GridShape& s = problem.shape;
  BUBBLESIM_CUDA_CHECK(cudaSetDevice(device_));
  if (!workspace_ || !workspace_->fits(s)) {
    workspace_.reset();  // free the old shape's memory before asking for the new one
    workspace_ = std::make_unique<Workspace>(s);
  }
  Workspace& ws = *workspace_;
  const std::size_t n = s.cellCount();
  for (int a = 0; a < s.dim; ++a)
    upload(ws.buffers.levels[0].weight[a], problem.face_weight[a], s.faceCount(a));
  upload(ws.buffers.b, b, n);
  upload(ws.buffers.x, p, n);
  BUBBLESIM_CUDA_CHECK(cudaEventRecord(ws.start));
  ws.multigrid.setCoefficients(s.dx);
  const PoissonResult result = s.dim == 3 ? ws.runPcg<3>(settings) : ws.runPcg<2>(settings);
  BUBBLESIM_CUDA_CHECK(cudaEventRecord(ws.stop));
  BUBBLESIM_CUDA_CHECK(cudaEventSynchronize(ws.stop));
  float ms = 0.0f;
  BUBBLESIM_CUDA_CHECK(cudaEventElapsedTime(&ms, ws.start, ws.stop));
  last_solve_ms_ = ms;
  download(p, ws.buffers.x, n);
  return result;
}

}  // namespace bubblesim::cuda
