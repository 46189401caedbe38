// bench_advection: velocity self-advection (docs/method.md §5 step 5), CUDA kernels and the OpenMP
// CPU twin, semi-Lagrangian and MacCormack (Selle et al. 2008), on a random smooth velocity at
// N^3 (up to 2 cells per step).
//
//   bench_advection [--sizes 128,256] [--repeat 20] [--out FILE.csv]
//
// CUDA: device time of the kernels by CUDA events (host <-> device copies excluded), median of
// --repeat calls after one warm-up. CPU: one call at 128^3, wall clock, all OpenMP threads.
// bytes_moved is the minimum traffic of one step: each input component read once and each
// output component written once, sum over a of faceCount(a) * 4 B * 2. MacCormack moves more
// (its forward result phi^ is written and read back once more, and both passes re-gather from
// cache), so its achieved_GBps is an effective bandwidth against the same minimum.
// fraction_of_3350GBps compares with the H100 SXM HBM3 peak.
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "core/flow/flow_views.h"
#include "core/grid/math_constants.h"
#include "cpu/flow/advection.h"
#include "cuda/advection.h"
#include "cuda/device_query.h"

namespace {

using bubblesim::AdvectionScheme;
using bubblesim::GridShape;
using bubblesim::kPi;

constexpr double kPeakGBps = 3350.0;  // H100 SXM HBM3
constexpr int kCpuSize = 128;

struct Options {
  std::vector<int> sizes = {128, 256};
  int repeat = 20;
  std::string out;
};

[[noreturn]] void usage(const char* why) {
  std::fprintf(stderr,
               "bench_advection: %s\nusage: bench_advection [--sizes 128,256] "
               "[--repeat 20] [--out FILE.csv]\n",
               why);
  std::exit(2);
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (i + 1 >= argc) usage(("missing value after " + arg).c_str());
    const std::string value = argv[++i];
    if (arg == "--sizes") {
      o.sizes.clear();
      std::stringstream list(value);
      std::string item;
      while (std::getline(list, item, ',')) {
        const int n = std::atoi(item.c_str());
        if (n < 2) usage("sizes must be integers >= 2");
        o.sizes.push_back(n);
      }
      if (o.sizes.empty()) usage("--sizes is empty");
    } else if (arg == "--repeat") {
      o.repeat = std::atoi(value.c_str());
      if (o.repeat < 1) usage("--repeat must be >= 1");
    } else if (arg == "--out") {
      o.out = value;
    } else {
      usage(("unknown option " + arg).c_str());
    }
  }
  return o;
}

// Random smooth MAC velocity at N^3 (dx = 1): per component, two separable sine modes of
// wavelength N/1..N/3 with random phases, amplitudes 1.2 and 0.8 cells per unit time.
struct Velocity {
  GridShape shape;
  std::vector<float> u[3];

  Velocity(int n, unsigned seed) {
    shape.dim = 3;
    shape.n[0] = shape.n[1] = shape.n[2] = n;
    shape.dx = 1.0;
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> wave(1, 3);
    std::uniform_real_distribution<double> phase(0.0, 2.0 * kPi);
    const double amplitude[2] = {1.2, 0.8};
    for (int a = 0; a < 3; ++a) {
      const int size[3] = {n + (a == 0), n + (a == 1), n + (a == 2)};
      u[a].assign(shape.faceCount(a), 0.0f);
      for (int mode = 0; mode < 2; ++mode) {
        std::vector<double> factor[3];
        for (int d = 0; d < 3; ++d) {
          const double k = 2.0 * kPi * wave(rng) / n, p = phase(rng);
          factor[d].resize(size[d]);
          for (int i = 0; i < size[d]; ++i)
            factor[d][i] = std::sin(k * (i + (d == a ? 0.0 : 0.5)) + p);
        }
        std::size_t index = 0;
        for (int k = 0; k < size[2]; ++k)
          for (int j = 0; j < size[1]; ++j)
            for (int i = 0; i < size[0]; ++i, ++index)
              u[a][index] +=
                  static_cast<float>(amplitude[mode] * factor[0][i] * factor[1][j] * factor[2][k]);
      }
    }
  }
  bubblesim::ConstMacView view() const { return {shape, {u[0].data(), u[1].data(), u[2].data()}}; }
};

struct MacBuffers {
  std::vector<float> u[3];
  explicit MacBuffers(const GridShape& shape) {
    for (int a = 0; a < 3; ++a) u[a].assign(shape.faceCount(a), 0.0f);
  }
  bubblesim::MacView view(const GridShape& shape) {
    return {shape, {u[0].data(), u[1].data(), u[2].data()}};
  }
};

double minimumBytes(const GridShape& shape) {
  double bytes = 0.0;
  for (int a = 0; a < shape.dim; ++a) bytes += 2.0 * shape.faceCount(a) * sizeof(float);
  return bytes;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

double maxRelativeDifference(const MacBuffers& a, const MacBuffers& b) {
  double diff = 0.0, scale = 0.0;
  for (int c = 0; c < 3; ++c)
    for (std::size_t i = 0; i < a.u[c].size(); ++i) {
      diff = std::max(diff, std::abs(static_cast<double>(a.u[c][i]) - b.u[c][i]));
      scale = std::max(scale, std::abs(static_cast<double>(b.u[c][i])));
    }
  return scale > 0.0 ? diff / scale : diff;
}

const char* schemeName(AdvectionScheme s) {
  return s == AdvectionScheme::kMacCormack ? "maccormack" : "semi_lagrangian";
}

struct Row {
  std::string backend;
  int n;
  AdvectionScheme scheme;
  double median_ms, bytes;
};

}  // namespace

int main(int argc, char** argv) {
  const Options options = parse(argc, argv);
  const AdvectionScheme schemes[] = {AdvectionScheme::kSemiLagrangian,
                                     AdvectionScheme::kMacCormack};
  std::vector<Row> rows;

  std::string why;
  const bool have_gpu = bubblesim::cuda::deviceCount(&why) > 0;
  if (have_gpu) {
    std::printf("GPU: %s\n", bubblesim::cuda::describeDevice(0).name.c_str());
  } else {
    std::printf("GPU: none (%s); CPU rows only\n", why.c_str());
  }
  std::printf("CPU: %d OpenMP threads\n", omp_get_max_threads());

  std::vector<int> sizes = options.sizes;
  if (std::find(sizes.begin(), sizes.end(), kCpuSize) == sizes.end()) sizes.push_back(kCpuSize);
  bubblesim::cuda::AdvectionWorkspace workspace;
  const double dt = 1.0;
  for (int n : sizes) {
    const bool on_gpu =
        have_gpu && std::find(options.sizes.begin(), options.sizes.end(), n) != options.sizes.end();
    const bool on_cpu = n == kCpuSize;
    const Velocity velocity(n, 2024u + static_cast<unsigned>(n));
    const double bytes = minimumBytes(velocity.shape);
    for (AdvectionScheme scheme : schemes) {
      MacBuffers gpu_out(velocity.shape);
      if (on_gpu) {
        workspace.advectVelocity(velocity.view(), gpu_out.view(velocity.shape), dt, scheme);
        std::vector<double> ms;
        for (int r = 0; r < options.repeat; ++r) {
          workspace.advectVelocity(velocity.view(), gpu_out.view(velocity.shape), dt, scheme);
          ms.push_back(workspace.lastKernelMilliseconds());
        }
        rows.push_back({"cuda", n, scheme, median(ms), bytes});
      }
      if (on_cpu) {
        MacBuffers cpu_out(velocity.shape);
        const auto start = std::chrono::steady_clock::now();
        bubblesim::cpu::advectVelocity(velocity.view(), cpu_out.view(velocity.shape), dt, scheme);
        const double ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count();
        rows.push_back({"cpu", n, scheme, ms, bytes});
        if (on_gpu)
          std::printf("check N=%d %s: max |cuda - cpu| / max |cpu| = %.3g\n", n, schemeName(scheme),
                      maxRelativeDifference(gpu_out, cpu_out));
      }
    }
  }

  std::ostringstream csv;
  csv << "backend,N,scheme,median_ms,bytes_moved,achieved_GBps,fraction_of_3350GBps\n";
  for (const Row& r : rows) {
    const double gbps = r.bytes / (r.median_ms * 1e-3) / 1e9;
    char line[256];
    std::snprintf(line, sizeof line, "%s,%d,%s,%.4f,%.0f,%.2f,%.4f\n", r.backend.c_str(), r.n,
                  schemeName(r.scheme), r.median_ms, r.bytes, gbps, gbps / kPeakGBps);
    csv << line;
  }
  std::cout << csv.str();
  if (!options.out.empty()) {
    std::ofstream file(options.out);
    file << csv.str();
    if (!file) {
      std::fprintf(stderr, "bench_advection: cannot write %s\n", options.out.c_str());
      return 1;
    }
  }
  return 0;
}
