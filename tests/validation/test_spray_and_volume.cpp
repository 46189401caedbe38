// The two MLSLS rules that hold a region's volume where its interface breaks up below the
// grid's resolution (cpu/tracking/grid_to_particle.cpp, docs/method.md §4 step 3): the spray rule
// removes particles of too few same-facing neighbours, and the volume correction moves a
// region's particles along their normals towards its rest volume.
#include <gtest/gtest.h>

#include <cmath>

#include "apps/pipeline/initial_state.h"
#include "core/regions/region_statistics.h"
#include "core/scene/scene_parser.h"
#include "cpu/tracking/mlsls_tracker.h"

namespace bubblesim {
namespace {

// A gas circle (R = 8 cells) at rest in a liquid box, 48²; both rules are opt-in.
Scene circleScene(bool volume_correction, int min_neighbours) {
  nlohmann::json doc = {
      {"dimension", 2},
      {"domain", {{"size", {1.0, 1.0}}, {"resolution", 48}}},
      {"phases",
       {{"water", {{"kind", "liquid"}, {"density", 1000}}}, {"air", {{"kind", "gas"}, {"density", 1}}}}},
      {"ambient", {{"name", "pool"}, {"phase", "water"}}},
      {"regions",
       {{{"name", "bubble"},
         {"phase", "air"},
         {"shape", {{"type", "circle"}, {"center", {0.47, 0.52}}, {"radius", 8.0 / 48}}}}}},
      {"method",
       {{"mlsls", {{"volume_correction", volume_correction}, {"min_neighbours", min_neighbours}}}}}};
  return parseScene(std::move(doc), "circle");
}

double bubbleVolume(const SimState<2>& state) {
  return regionStatistics(state.interfaces, state.velocity)[1].volume;
}

// Rebuilds the grid from the particles and corrects them, `passes` times (no advection).
void correct(SimState<2>& state, const cpu::MlslsSettings& settings, int passes) {
  for (int pass = 0; pass < passes; ++pass) {
    cpu::ParticleToGrid<2>(settings).run(state, 0.0);
    cpu::GridToParticle<2>(settings, false).run(state, 0.0);
    ++state.substep;
  }
  cpu::ParticleToGrid<2>(settings).run(state, 0.0);
}

// A rest volume 4% above the circle's: the correction brings the record there (δ ≤ Δx/4 per
// substep, so a few passes), where without it the volume stays what the particles hold.
TEST(TestSprayAndVolume, TheVolumeCorrectionBringsARegionToItsRestVolume) {
  for (const bool on : {true, false}) {
    const Scene scene = circleScene(on, 0);
    const cpu::MlslsSettings settings = cpu::MlslsSettings::fromScene(scene);
    SimState<2> state = makeInitialState<2>(scene);
    cpu::ParticleAdvection<2>(settings).initialize(state);
    cpu::ParticleToGrid<2>(settings).run(state, 0.0);
    const double start = bubbleVolume(state);
    const double rest = 1.04 * start;
    state.interfaces.table[1].rest_volume = rest;
    correct(state, settings, 12);
    const double end = bubbleVolume(state);
    if (on)
      EXPECT_NEAR(end / rest, 1.0, 2e-3) << "start " << start << " end " << end;
    else
      EXPECT_NEAR(end / start, 1.0, 2e-3) << "start " << start << " end " << end;
  }
}

// Three particles 3 cells outside the circle, debris of a broken piece: removed by the spray
// rule before reseeding, and the circle keeps every particle.
TEST(TestSprayAndVolume, TheSprayRuleRemovesIsolatedParticlesOnly) {
  const Scene scene = circleScene(false, 6);
  const cpu::MlslsSettings settings = cpu::MlslsSettings::fromScene(scene);
  SimState<2> state = makeInitialState<2>(scene);
  cpu::ParticleAdvection<2>(settings).initialize(state);
  cpu::ParticleToGrid<2>(settings).run(state, 0.0);
  cpu::GridToParticle<2>(settings, false).run(state, 0.0);  // a first pass settles the seeding
  cpu::ParticleToGrid<2>(settings).run(state, 0.0);
  const double dx = state.grid.dx();
  ParticleSet<2>& set = state.particles[1];
  for (int k = 0; k < 3; ++k) {
    set.position.push_back(Vec<2>(0.47 + (11.0 + 0.1 * k) * dx, 0.52));
    set.normal.push_back(Vec<2>(1.0, 0.0));
  }
  cpu::GridToParticle<2> stage(settings, false);
  stage.run(state, 0.0);
  EXPECT_EQ(stage.diagnostics().at("spray_removed"), 3.0);
  for (const Vec<2>& x : set.position) EXPECT_LT((x - Vec<2>(0.47, 0.52)).norm(), 10.0 * dx);
}

}  // namespace
}  // namespace bubblesim
