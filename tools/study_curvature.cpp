// study_curvature: curvature of a circle (docs/references.md §3, the paper's appendix E, issue #4).
// For each R/Δx and each of --offsets random cases (centre moved by a uniform sub-cell offset,
// particles seeded with their own scene seed), the per-interface-face curvature of the level-set
// and MLSLS trackers' "interface_curvature" stages against the exact (D−1)/R
// (tools/curvature_circle.h). The scene (radius, box, seed, MLSLS settings) is
// configs/validation/curvature_circle.json; the sweep is given on the command line.
//
//   study_curvature [--scene FILE] [--ratios 4,6,8,12,16,24,32] [--offsets 20] [--seed N]
//                   [--dimension 2] [--cycles 0] [--grid-seeded 0] [--out FILE.csv]
//
// --cycles N: N particle-to-grid + grid-to-particle passes first (the state of a running
// simulation); --grid-seeded 1: the particles seeded on the grid's φ only, as reseeding places
// them mid-run (a run seeds them onto the scene's exact shape at t = 0).
//
// CSV: tracker,dimension,R_over_dx,offset,axis,angle_deg,kappa,exact,rel_error, one row per
// interface face; on stdout a summary per tracker and R/Δx, and the particles' largest distance
// from the circle and normal error (over all cases, when the curvature is measured).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tools/curvature_circle.h"
#include "tools/study_arguments.h"

namespace {

using namespace bubblesim;

struct Options {
  std::string scene = BUBBLESIM_SOURCE_DIR "/configs/validation/curvature_circle.json";
  std::vector<double> ratios = {4, 6, 8, 12, 16, 24, 32};
  int offsets = 20;
  long seed = -1;  // -1: the scene's seed
  int dimension = 2;
  int cycles = 0;
  bool grid_seeded = false;
  std::string out;
};

[[noreturn]] void usage(const std::string& why) {
  std::fprintf(stderr,
               "study_curvature: %s\nusage: study_curvature [--scene FILE] [--ratios "
               "4,6,8,12,16,24,32] [--offsets 20] [--seed N] [--dimension 2|3] [--cycles 0] "
               "[--grid-seeded 0|1] [--out FILE.csv]\n",
               why.c_str());
  std::exit(2);
}

Options parse(int argc, char** argv) {
  Options o;
  study::forEachOption(
      argc, argv,
      [&o](const std::string& arg, const std::string& value) {
        if (arg == "--scene") {
          o.scene = value;
        } else if (arg == "--ratios") {
          o.ratios = study::numberList(value);
        } else if (arg == "--offsets") {
          o.offsets = std::max(1, std::stoi(value));
        } else if (arg == "--seed") {
          o.seed = std::stol(value);
        } else if (arg == "--dimension") {
          o.dimension = std::stoi(value);
          if (o.dimension != 2 && o.dimension != 3) usage("--dimension is 2 or 3");
        } else if (arg == "--cycles") {
          o.cycles = std::max(0, std::stoi(value));
        } else if (arg == "--grid-seeded") {
          o.grid_seeded = value == "1";
        } else if (arg == "--out") {
          o.out = value;
        } else {
          usage("unknown option " + arg);
        }
      },
      usage);
  return o;
}

struct Summary {
  std::size_t faces = 0;
  double sum = 0, sum2 = 0, max = 0;
  void add(double e) {
    ++faces;
    sum += e;
    sum2 += e * e;
    max = std::max(max, e);
  }
  double mean() const { return sum / static_cast<double>(faces); }
  double stddev() const { return std::sqrt(std::max(0.0, sum2 / faces - mean() * mean())); }
};

}  // namespace

int main(int argc, char** argv) {
  const Options options = parse(argc, argv);
  std::ifstream in(options.scene);
  if (!in) usage("cannot read " + options.scene);
  const nlohmann::json base = nlohmann::json::parse(in);
  const std::uint64_t seed = options.seed >= 0 ? static_cast<std::uint64_t>(options.seed)
                                               : base.value("seed", std::uint64_t{1});
  std::ostringstream csv;
  csv << "tracker,dimension,R_over_dx,offset,axis,angle_deg,kappa,exact,rel_error\n";
  std::printf("%-8s %8s %6s %11s %11s %11s\n", "tracker", "R/dx", "faces", "mean", "max", "std");
  for (std::size_t r = 0; r < options.ratios.size(); ++r) {
    Summary summary[2];
    double position_error = 0, normal_error = 0;
    for (int k = 0; k < options.offsets; ++k) {
      study::CircleCase c = study::randomCircleCase(seed, options.ratios[r], k, options.dimension);
      c.cycles = options.cycles;
      c.grid_seeded = options.grid_seeded;
      const Scene scene = study::circleScene(base, c);
      const study::CircleCurvatures m =
          c.dimension == 2 ? study::measureCircle<2>(scene, c) : study::measureCircle<3>(scene, c);
      position_error = std::max(position_error, m.position_error);
      normal_error = std::max(normal_error, m.normal_error);
      int t = 0;
      for (const auto* faces : {&m.levelset, &m.mlsls}) {
        const char* tracker = t == 0 ? "levelset" : "mlsls";
        for (const study::FaceCurvature& f : *faces) {
          summary[t].add(f.relError());
          char row[256];
          std::snprintf(row, sizeof row, "%s,%d,%g,%d,%d,%.4f,%.8g,%.8g,%.6g\n", tracker,
                        c.dimension, c.ratio, k, f.axis, f.angle, f.kappa, f.exact, f.relError());
          csv << row;
        }
        ++t;
      }
    }
    for (int t = 0; t < 2; ++t)
      std::printf("%-8s %8g %6zu %11.4e %11.4e %11.4e\n", t == 0 ? "levelset" : "mlsls",
                  options.ratios[r], summary[t].faces, summary[t].mean(), summary[t].max,
                  summary[t].stddev());
    std::printf("particles %g max_position_error_dx %.4e max_normal_error_rad %.4e\n",
                options.ratios[r], position_error, normal_error);
    std::fflush(stdout);
  }
  if (!options.out.empty()) {
    std::ofstream file(options.out);
    file << csv.str();
    if (!file) usage("cannot write " + options.out);
  }
  return 0;
}
