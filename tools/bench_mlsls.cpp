// bench_mlsls: throughput of the MLSLS tracker's particle stages (issue #4 benchmark):
// particle-to-grid (appendix B: closest particle, MLS fit, Newton projection), grid-to-particle
// (normals and circle-consistent curvatures from the fits, reseeding, removal), the MLS interface
// curvature (the particles' curvatures averaged at each interface face: as in a run, from
// grid-to-particle's fits, and as `interface_curvature_refit` with a fit of its own per particle
// of both regions; its rate counts the particles of both, the ambient's and the sphere's) and
// particle advection (SSP-RK3 + normal update), in particles per second per thread, for a 3D
// sphere sampled at n_seed = 16 per interface cell.
// The grid is sized so the sphere holds the requested particle count; the velocity is a rigid
// rotation (0.5 cell per substep at the sphere's rim).
//
//   bench_mlsls [--particles 100000,1000000] [--threads 1,2] [--repeat 3] [--out FILE.csv]
//
// Wall clock (steady_clock), median of --repeat runs after one warm-up.
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/grid/mac_field.h"
#include "cpu/tracking/levelset_tracker.h"
#include "cpu/tracking/mlsls_tracker.h"

namespace {

using namespace bubblesim;

struct Options {
  std::vector<long> particles = {100000, 1000000};
  std::vector<int> threads = {1, 2};
  int repeat = 3;
  std::string out;
};

std::vector<long> numbers(const std::string& text) {
  std::vector<long> v;
  std::stringstream s(text);
  std::string item;
  while (std::getline(s, item, ',')) v.push_back(std::stol(item));
  return v;
}

[[noreturn]] void usage(const char* why) {
  std::fprintf(stderr,
               "bench_mlsls: %s\nusage: bench_mlsls [--particles 100000,1000000] "
               "[--threads 1,2] [--repeat 3] [--out FILE.csv]\n",
               why);
  std::exit(2);
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; i += 2) {
    const std::string arg = argv[i];
    if (i + 1 >= argc) usage(("missing value after " + arg).c_str());
    const std::string value = argv[i + 1];
    if (arg == "--particles") {
      o.particles = numbers(value);
    } else if (arg == "--threads") {
      o.threads.clear();
      for (long t : numbers(value)) o.threads.push_back(static_cast<int>(t));
    } else if (arg == "--repeat") {
      o.repeat = std::max(1, std::stoi(value));
    } else if (arg == "--out") {
      o.out = value;
    } else {
      usage(("unknown option " + arg).c_str());
    }
  }
  return o;
}

template <typename F>
double medianSeconds(int repeat, F&& f) {
  f();  // warm-up
  std::vector<double> t;
  for (int r = 0; r < repeat; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const Options options = parse(argc, argv);
  std::ostringstream csv;
  csv << "particles,grid,threads,stage,seconds,particles_per_second_per_thread\n";
  for (long target : options.particles) {
    // Measured: about 0.9 × 16 particles per dx² of sphere area after in-cell seeding.
    const double radius_cells = std::sqrt(static_cast<double>(target) / (16.0 * 0.9 * 4 * M_PI));
    const int n = static_cast<int>(std::ceil(2 * radius_cells + 16));
    const Grid<3> grid(Vec<3>::Zero(), 1.0 / n, Index<3>::Constant(n));
    const double dx = grid.dx(), radius = radius_cells * dx;
    const Vec<3> centre = Vec<3>::Constant(0.5);
    const float band = static_cast<float>(4.5 * dx);
    RegionalLevelSet<3> exact(grid, Index<3>::Zero(), grid.resolution(), band);
    exact.forEachCell([&](const Index<3>& c) {
      exact.set(c, static_cast<float>((grid.cellCenter(c) - centre).norm() - radius));
    });
    cpu::MlslsSettings settings;
    settings.particles_per_cell = 16;
    settings.removal_radius = 0.125;
    const ParticleSet<3> seeded = cpu::seedParticles(exact, grid, settings, 1, 0);
    // The two regions of a bubble's run for the curvature: the ambient (0) outside, the sphere (1).
    RegionalLevelSet<3> outside(grid, Index<3>::Zero(), grid.resolution(), band);
    exact.forEachCell([&](const Index<3>& c) { outside.set(c, -exact.value(c)); });
    // Rigid rotation about z, 0.5 cells per substep at the rim.
    SimState<3> state;
    state.grid = grid;
    state.velocity = MacField<3>(grid);
    const double omega = 1.0;
    for (int a = 0; a < 2; ++a) {
      std::vector<float>& u = state.velocity.component(a);
      for (std::size_t f = 0; f < u.size(); ++f) {
        const Vec<3> x = grid.faceCenter(a, grid.faceFromLinear(a, f)) - centre;
        u[f] = static_cast<float>(a == 0 ? -omega * x[1] : omega * x[0]);
      }
    }
    const double dt = 0.5 * dx / (omega * radius);
    for (int threads : options.threads) {
      omp_set_num_threads(threads);
      RegionalLevelSet<3> phi;
      std::vector<OwnFit<3>> own;  // the particle-to-grid fits grid-to-particle takes over
      const double p2g = medianSeconds(options.repeat, [&] {
        cpu::reconstructLevelSet(seeded, grid, band, settings, false, exact, phi, nullptr, &own);
      });
      // With the curvatures from its fits, as in a run with surface tension: taking the fits
      // particle-to-grid made, and fitting every particle itself.
      std::vector<double> fitted;
      const double g2p = medianSeconds(options.repeat, [&] {
        ParticleSet<3> set = seeded;
        cpu::correctParticles(phi, grid, settings, 1, 1, set, &fitted, &own);
      });
      const double g2p_refit = medianSeconds(options.repeat, [&] {
        ParticleSet<3> set = seeded;
        cpu::correctParticles(phi, grid, settings, 1, 1, set, &fitted);
      });
      state.interfaces.band = band;
      state.interfaces.phi = {outside, exact};
      state.interfaces.chi = Field<std::int32_t, 3>(grid);
      state.interfaces.phi_global = Field<float, 3>(grid);
      cpu::projectOverlapsAndRebuild(state.interfaces);
      state.particles = {cpu::seedParticles(outside, grid, settings, 0, 0), seeded};
      cpu::MlsCurvature<3> curvature(settings);
      // As in a run (grid_to_particle has fitted every particle's curvature this substep), and
      // with every fit done by the stage itself.
      cpu::GridToParticle<3>(settings, /*fit_curvatures=*/true).run(state, dt);
      const std::vector<std::vector<double>> from_g2p = state.particle_curvature;
      const double kappa = medianSeconds(options.repeat, [&] {
        state.particle_curvature = from_g2p;
        state.particle_curvature_substep = state.substep;
        curvature.run(state, dt);
      });
      const double refit = medianSeconds(options.repeat, [&] { curvature.run(state, dt); });
      const double both =
          static_cast<double>(state.particles[0].size() + state.particles[1].size());
      cpu::ParticleAdvection<3> advection(settings);
      const double adv = medianSeconds(options.repeat, [&] {
        state.particles.assign(1, seeded);
        advection.run(state, dt);
      });
      const double count = static_cast<double>(seeded.size());
      struct Row {
        const char* stage;
        double seconds, processed;
      };
      for (const Row& row :
           {Row{"particle_to_grid", p2g, count}, Row{"grid_to_particle", g2p, count},
            Row{"grid_to_particle_refit", g2p_refit, count},
            Row{"interface_curvature", kappa, both}, Row{"interface_curvature_refit", refit, both},
            Row{"advect_interfaces", adv, count}}) {
        const double rate = row.processed / row.seconds / threads;
        csv << seeded.size() << "," << n << "^3," << threads << "," << row.stage << ","
            << row.seconds << "," << rate << "\n";
        std::printf(
            "%9zu particles  %4d^3  %2d threads  %-25s %8.3f s  %10.0f particles/s/thread\n",
            seeded.size(), n, threads, row.stage, row.seconds, rate);
        std::fflush(stdout);
      }
    }
  }
  if (!options.out.empty()) std::ofstream(options.out) << csv.str();
  return 0;
}
