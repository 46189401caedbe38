// Curvature of a circle (docs/references.md §3, the paper's appendix E, issue #4): the CI variant
// of tools/study_curvature.py at R/Δx = 8, the first cases of the study's sweep, against the
// issue's targets at R/Δx = 8: MLS below the level set, max relative error ≤ 1e-2, on particles
// seeded on the grid's φ (as reseeding places them mid-run). The product's MLS curvature uses the
// circle-consistent fit (cpu/tracking/mls_surface.h), exact on particles on the circle — where a
// run seeds them at t = 0 (snapToExactSurface). A broken fit (linear fallback: κ = 0; wrong weights
// or frame) fails by an order of magnitude.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "tools/curvature_circle.h"

namespace bubblesim {
namespace {

struct Errors {
  double mean = 0, max = 0, std = 0;  // of the relative error |κ − 1/R|·R
};

Errors errors(const std::vector<study::FaceCurvature>& faces) {
  Errors e;
  double squares = 0;
  for (const study::FaceCurvature& f : faces) {
    e.mean += f.relError() / static_cast<double>(faces.size());
    squares += f.relError() * f.relError() / static_cast<double>(faces.size());
    e.max = std::max(e.max, f.relError());
  }
  e.std = std::sqrt(std::max(0.0, squares - e.mean * e.mean));
  return e;
}

struct Measured {
  std::vector<study::FaceCurvature> levelset, seeded, grid;
};

Measured measureAtEight(int cases) {
  std::ifstream in(BUBBLESIM_SOURCE_DIR "/configs/validation/curvature_circle.json");
  const nlohmann::json base = nlohmann::json::parse(in);
  Measured m;
  for (int k = 0; k < cases; ++k) {
    study::CircleCase c = study::randomCircleCase(base.value("seed", 1u), 8.0, k, 2);
    const study::CircleCurvatures seeded = study::measureCircle<2>(study::circleScene(base, c), c);
    c.grid_seeded = true;
    const study::CircleCurvatures grid = study::measureCircle<2>(study::circleScene(base, c), c);
    m.levelset.insert(m.levelset.end(), seeded.levelset.begin(), seeded.levelset.end());
    m.seeded.insert(m.seeded.end(), seeded.mlsls.begin(), seeded.mlsls.end());
    m.grid.insert(m.grid.end(), grid.mlsls.begin(), grid.mlsls.end());
  }
  return m;
}

TEST(TestCurvatureCircle, MlsCurvatureAtEightCellsPerRadius) {
  const Measured m = measureAtEight(5);
  const Errors ls = errors(m.levelset), seeded = errors(m.seeded), grid = errors(m.grid);
  std::printf(
      "R/dx = 8, %zu faces: levelset mean %.3e max %.3e; mlsls grid-seeded mean %.3e max %.3e; "
      "mlsls seeded (on the circle) mean %.3e max %.3e\n",
      m.levelset.size(), ls.mean, ls.max, grid.mean, grid.max, seeded.mean, seeded.max);
  ASSERT_GT(m.grid.size(), 250u);  // ≈ 8 R/Δx interface faces per case
  ASSERT_GT(m.seeded.size(), 250u);
  // On the circle the fit is exact: rounding only (study: 0 in float).
  EXPECT_LE(seeded.max, 1e-4);
  // The targets on grid-seeded particles (study, 20 cases: mean 7.5e-4, max 3.6e-3; the
  // level set's mean 2.2e-3).
  EXPECT_LE(grid.max, 1e-2);
  EXPECT_LT(grid.mean, ls.mean);
  // The level-set baseline on the exact signed distance (study: mean 2.2e-3, max 5.1e-3).
  EXPECT_LT(ls.max, 6e-3);
}

Vec<2> centreOf(const Scene& scene) {
  const auto& centre = scene.regions.front().shape.center;
  return Vec<2>(centre[0], centre[1]);
}

// The curvature stage takes each particle's curvature from grid-to-particle's fit of the same
// substep (one fit per particle, SimState::particle_curvature) where the fit's normal barely
// turned from the one that framed it. From the second pass on, as in a run (the normals come
// from the previous substep's fits), refitting every particle gives the same face curvatures to
// rounding. (After the first pass on grid-seeded normals, whose frames turn by up to 0.8°, they
// differ by up to 7.8e-4·(1/R), mean error 6.6e-4 against 6.2e-4: a run seeds onto the exact
// shapes with exact normals.)
TEST(TestCurvatureCircle, CurvatureStageReusesTheGridToParticleFits) {
  std::ifstream in(BUBBLESIM_SOURCE_DIR "/configs/validation/curvature_circle.json");
  const nlohmann::json base = nlohmann::json::parse(in);
  study::CircleCase c = study::randomCircleCase(base.value("seed", 1u), 8.0, 0, 2);
  c.grid_seeded = true;
  const Scene scene = study::circleScene(base, c);
  const cpu::MlslsSettings settings = cpu::MlslsSettings::fromScene(scene);
  SimState<2> state = makeInitialState<2>(scene);
  cpu::ParticleAdvection<2>(settings).initialize(state);
  for (int pass = 0; pass < 2; ++pass) {
    cpu::ParticleToGrid<2>(settings).run(state, 0.0);
    cpu::GridToParticle<2>(settings, /*fit_curvatures=*/true).run(state, 0.0);
  }
  SimState<2> refit = state;
  refit.particle_curvature_substep = -1;  // as if grid-to-particle had not fitted them

  cpu::MlsCurvature<2> reusing(settings), fitting(settings);
  reusing.run(state, 0.0);
  fitting.run(refit, 0.0);
  std::size_t particles = 0;
  for (const ParticleSet<2>& set : state.particles) particles += set.size();
  EXPECT_GT(reusing.diagnostics().at("reused_fits"), 0.9 * static_cast<double>(particles));
  EXPECT_EQ(fitting.diagnostics().at("reused_fits"), 0.0);
  const double radius = scene.regions.front().shape.radius;
  double largest = 0.0;
  std::size_t faces = 0;
  for (int axis = 0; axis < 2; ++axis)
    for (std::size_t f = 0; f < state.interface_curvature.component(axis).size(); ++f) {
      const double a = state.interface_curvature.component(axis)[f];
      const double b = refit.interface_curvature.component(axis)[f];
      faces += a != 0.0 ? 1 : 0;
      largest = std::max(largest, std::abs(a - b) * radius);
    }
  ASSERT_GT(faces, 40u);
  const Errors shared = errors(study::faceCurvatures(state, centreOf(scene), radius, 1));
  const Errors own = errors(study::faceCurvatures(refit, centreOf(scene), radius, 1));
  std::printf("shared: mean %.3e max %.3e; own fits: mean %.3e max %.3e; largest difference %.3e\n",
              shared.mean, shared.max, own.mean, own.max, largest);
  EXPECT_LT(largest, 1e-5);
}

}  // namespace
}  // namespace bubblesim
