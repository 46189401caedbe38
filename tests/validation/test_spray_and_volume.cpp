// The two MLSLS rules that hold a region's volume where its interface breaks up below the
// grid's resolution (cpu/tracking/grid_to_particle.cpp, docs/method.md §4 step 3): the spray rule
// removes particles of too few same-facing neighbours, and the volume correction moves a
// region's particles along their normals towards its rest volume. And the levelset tracker's
// volume correction (cpu/tracking/levelset_stages.cpp), which shifts a region's φ_i instead.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <utility>

#include "apps/pipeline/initial_state.h"
#include "apps/pipeline/stage_factory.h"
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
       {{"water", {{"kind", "liquid"}, {"density", 1000}}},
        {"air", {{"kind", "gas"}, {"density", 1}}}}},
      {"ambient", {{"name", "pool"}, {"phase", "water"}}},
      {"regions",
       {{{"name", "bubble"},
         {"phase", "air"},
         {"shape", {{"type", "circle"}, {"center", {0.47, 0.52}}, {"radius", 8.0 / 48}}}}}},
      {"method",
       {{"mlsls",
         {{"volume_correction", volume_correction}, {"min_neighbours", min_neighbours}}}}}};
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

// A bubble of 6.4 cells rising in the rising-bubbles fluids (configs/paper/rising_bubbles_2d.json)
// at 64 x 96, 6 frames with levelset: the advection's numerical diffusion shrinks it by several
// percent; with /method/levelset/volume_correction it keeps its rest volume, and it rises as far.
TEST(TestSprayAndVolume, TheLevelSetVolumeCorrectionHoldsARisingBubble) {
  auto rise = [](bool correction) {
    const nlohmann::json circle = {{"type", "circle"}, {"center", {0.5, 0.25}}, {"radius", 0.1}};
    nlohmann::json doc = {
        {"dimension", 2},
        {"domain", {{"size", {1.0, 1.5}}, {"resolution", 64}}},
        {"time", {{"fps", 24}, {"frames", 6}}},
        {"gravity", {0.0, -9.81}},
        {"surface_tension", 10},
        {"phases",
         {{"water", {{"kind", "liquid"}, {"density", 1000}, {"viscosity", 1.3}}},
          {"air", {{"kind", "gas"}, {"density", 100}, {"viscosity", 0.13}}}}},
        {"ambient", {{"name", "pool"}, {"phase", "water"}}},
        {"regions", {{{"name", "bubble"}, {"phase", "air"}, {"shape", circle}}}},
        {"method", {{"tracker", "levelset"}, {"levelset", {{"volume_correction", correction}}}}}};
    const Scene scene = parseScene(doc, "rise");
    Pipeline<2> pipeline(scene, Device::kCpu);
    for (int f = 0; f < 6; ++f) pipeline.simulation.advanceFrame();
    const SimState<2>& state = pipeline.simulation.state();
    const auto rows = regionStatistics(state.interfaces, state.velocity);
    return std::pair{rows[1].volume / state.interfaces.table[1].rest_volume - 1,
                     rows[1].centroid[1]};
  };
  const auto [loss, height] = rise(false);
  const auto [held, height_held] = rise(true);
  std::printf(
      "levelset, 6 frames: volume %+.3f%% without the correction, %+.4f%% with; "
      "centroid y %.4f and %.4f\n",
      100 * loss, 100 * held, height, height_held);
  EXPECT_LT(loss, -0.02);
  EXPECT_LT(std::abs(held), 0.001);
  EXPECT_NEAR(height_held, height, 0.1 / 64);  // within a tenth of a cell
}

}  // namespace
}  // namespace bubblesim
