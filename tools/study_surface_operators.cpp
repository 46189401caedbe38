// study_surface_operators: convergence of the interfacial flow's SPH surface operators
// (cpu/film/surface_sph.h, issue #19) on a circle (2D), a sphere and a torus (3D) against the
// exact surface gradient, divergence and Laplace–Beltrami of f = x z + y + x²/2 (x y + y + x²/2
// in 2D; tests/support/surface_samples.h), and the summed particle area against the exact one.
// The spacing halves from level to level with the kernel's support a fixed number of spacings;
// each row is one sampling, with the observed order of the relative L2 error against the row
// before it.
//
//   study_surface_operators [--surfaces circle,sphere,torus] [--levels 4] [--support 3]
//                           [--jitters 0,0.5] [--out FILE]
//
// The divergence is taken of the exact surface gradient, whose divergence is the Laplace–Beltrami.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "core/grid/math_constants.h"
#include "cpu/film/surface_sph.h"
#include "tests/support/surface_samples.h"
#include "tools/study_arguments.h"

namespace {

using namespace bubblesim;

struct Options {
  std::vector<std::string> surfaces{"circle", "sphere", "torus"};
  int levels = 4;
  double support = 3.0;  // h in spacings
  std::vector<double> jitters{0.0, 0.5};
  std::string out;
};

[[noreturn]] void fail(const std::string& message) {
  std::fprintf(stderr, "study_surface_operators: %s\n", message.c_str());
  std::exit(2);
}

Options parse(int argc, char** argv) {
  Options o;
  study::forEachOption(
      argc, argv,
      [&](const std::string& name, const std::string& value) {
        if (name == "--surfaces") {
          o.surfaces.clear();
          std::stringstream s(value);
          for (std::string item; std::getline(s, item, ',');) o.surfaces.push_back(item);
        } else if (name == "--levels") {
          o.levels = std::stoi(value);
        } else if (name == "--support") {
          o.support = std::stod(value);
        } else if (name == "--jitters") {
          o.jitters = study::numberList(value);
        } else if (name == "--out") {
          o.out = value;
        } else {
          fail("unknown option " + name);
        }
      },
      fail);
  for (const std::string& s : o.surfaces)
    if (s != "circle" && s != "sphere" && s != "torus") fail("unknown surface " + s);
  return o;
}

// Relative L2 and max errors of computed values against exact ones.
struct Error {
  double l2 = 0.0, max = 0.0;
};

template <typename T>
double magnitude2(const T& v) {
  if constexpr (std::is_arithmetic_v<T>)
    return v * v;
  else
    return v.squaredNorm();
}

template <typename T>
Error errorOf(const std::vector<T>& computed, const std::vector<T>& exact) {
  double e2 = 0.0, x2 = 0.0, emax = 0.0, xmax = 0.0;
  for (std::size_t i = 0; i < exact.size(); ++i) {
    const double d = magnitude2<T>(computed[i] - exact[i]), x = magnitude2<T>(exact[i]);
    e2 += d;
    x2 += x;
    emax = std::max(emax, d);
    xmax = std::max(xmax, x);
  }
  return {std::sqrt(e2 / x2), std::sqrt(emax / xmax)};
}

constexpr cpu::SurfaceOperator kKinds[] = {cpu::SurfaceOperator::kSph,
                                           cpu::SurfaceOperator::kCorrectedSph,
                                           cpu::SurfaceOperator::kLeastSquares};
constexpr const char* kKindNames[] = {"sph", "corrected_sph", "least_squares"};

struct Row {
  double spacing = 0.0;
  std::size_t points = 0, fallbacks = 0;
  double neighbours = 0.0, area_error = 0.0;
  Error gradient, divergence, laplacian;
};

template <int D>
Row measure(const testing::SurfaceSample<D>& s, double support, double exact_area,
            cpu::SurfaceOperator kind) {
  using F = testing::TestFunction<D>;
  const std::size_t n = s.position.size();
  std::vector<double> f(n), lap(n);
  std::vector<Vec<D>> grad(n);
  for (std::size_t i = 0; i < n; ++i) {
    f[i] = F::value(s.position[i]);
    grad[i] = F::surfaceGradient(s.position[i], s.normal[i]);
    lap[i] = F::laplaceBeltrami(s.position[i], s.normal[i], s.curvature[i]);
  }
  const cpu::SurfaceSph<D> sph(s.position, s.normal, support * s.spacing, kind);
  Row row;
  row.points = n;
  row.spacing = s.spacing;
  row.fallbacks = sph.fallbacks();
  row.gradient = errorOf(sph.gradient(f), grad);
  row.divergence = errorOf(sph.divergence(grad), lap);
  row.laplacian = errorOf(sph.laplacian(f), lap);
  row.neighbours = sph.meanNeighbours();
  double area = 0.0;
  for (double a : sph.area()) area += a;
  row.area_error = area / exact_area - 1.0;
  return row;
}

Row sampleAndMeasure(const std::string& surface, int level, double jitter, double support,
                     cpu::SurfaceOperator kind) {
  const unsigned seed = 17u + static_cast<unsigned>(level);
  if (surface == "circle") {
    const int n = 64 << level;
    return measure<2>(testing::circleSample(1.0, n, jitter, seed), support, 2.0 * kPi, kind);
  }
  if (surface == "sphere") {
    const int n = 1000 << (2 * level);
    return measure<3>(testing::sphereSample(1.0, n, jitter, seed), support, 4.0 * kPi, kind);
  }
  const double big_r = 1.0, a = 0.4, spacing = 0.12 / (1 << level);
  return measure<3>(testing::torusSample(big_r, a, spacing, jitter, seed), support,
                    4.0 * kPi * kPi * big_r * a, kind);
}

double order(double e_coarse, double e_fine, double s_coarse, double s_fine) {
  return std::log(e_coarse / e_fine) / std::log(s_coarse / s_fine);
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  std::ofstream file;
  if (!o.out.empty()) {
    file.open(o.out);
    if (!file) fail("cannot write " + o.out);
  }
  std::ostream& out = o.out.empty() ? std::cout : file;
  out << "surface,jitter,support,operator,points,spacing,neighbours,fallbacks,area_error,"
         "gradient_l2,gradient_max,gradient_order,divergence_l2,divergence_max,divergence_order,"
         "laplacian_l2,laplacian_max,laplacian_order\n";
  for (const std::string& surface : o.surfaces)
    for (double jitter : o.jitters)
      for (int k = 0; k < 3; ++k) {
        Row last;
        for (int level = 0; level < o.levels; ++level) {
          const Row r = sampleAndMeasure(surface, level, jitter, o.support, kKinds[k]);
          auto ord = [&](const Error& now, const Error& before) {
            return level == 0 ? std::nan("") : order(before.l2, now.l2, last.spacing, r.spacing);
          };
          char line[1024];
          std::snprintf(line, sizeof line,
                        "%s,%g,%g,%s,%zu,%.5g,%.1f,%zu,%.3e,%.3e,%.3e,%.2f,%.3e,%.3e,%.2f,%.3e,"
                        "%.3e,%.2f\n",
                        surface.c_str(), jitter, o.support, kKindNames[k], r.points, r.spacing,
                        r.neighbours, r.fallbacks, r.area_error, r.gradient.l2, r.gradient.max,
                        ord(r.gradient, last.gradient), r.divergence.l2, r.divergence.max,
                        ord(r.divergence, last.divergence), r.laplacian.l2, r.laplacian.max,
                        ord(r.laplacian, last.laplacian));
          out << line << std::flush;
          if (!o.out.empty()) std::fputs(line, stdout);
          last = r;
        }
      }
  return 0;
}
