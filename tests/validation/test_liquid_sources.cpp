// Liquid sources (/sources, cpu/sources/liquid_sources.h, docs/method.md "Sources") on small
// scenes of the real pipeline, both trackers: a jet pours down through the open top of a box
// into a tank; the liquid that comes in is the patch's flux, the tank's rest volume follows it,
// the jet reaches down, the inflow stops on time, and a resume continues bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/grid/math_constants.h"
#include "cpu/sources/nozzle.h"
#include "tests/validation/pipeline_run.h"

namespace bubblesim {
namespace {

using json = nlohmann::json;

// Water (y < 0.3) under air in a unit box, 48², the top open; a jet of half-width 0.06 at 1 m/s
// through the top at x = 0.5 (6 faces of the patch: 0.125 m wide, 0.125 m²/s).
json jetScene(const std::string& tracker, const json& source_changes = json::object()) {
  json source = {{"name", "jet"},   {"region", "tank"}, {"side", "y+"},
                 {"centre", {0.5}}, {"radius", 0.06},   {"speed", 1.0}};
  source.merge_patch(source_changes);
  return {{"dimension", 2},
          {"domain", {{"size", {1.0, 1.0}}, {"resolution", 48}}},
          {"time", {{"fps", 24}, {"frames", 6}}},
          {"gravity", {0.0, -9.81}},
          {"surface_tension", 0.07},
          {"phases",
           {{"water", {{"kind", "liquid"}, {"density", 1000}, {"viscosity", 1e-3}}},
            {"air", {{"kind", "gas"}, {"density", 1.2}, {"viscosity", 1.8e-5}}}}},
          {"ambient", {{"name", "air"}, {"phase", "air"}}},
          {"regions",
           {{{"name", "tank"},
             {"phase", "water"},
             {"shape", {{"type", "box"}, {"min", {0, 0}}, {"max", {1, 0.3}}}}}}},
          {"boundary", {{"y+", "open"}}},
          {"sources", json::array({source})},
          {"method", {{"tracker", tracker}}}};
}

using JetRun = testing::PipelineRun2D;

constexpr double kPatchWidth = 6.0 / 48, kSpeed = 1.0, kNozzleDepth = 2.0 / 48;

class TestLiquidSources : public ::testing::TestWithParam<std::string> {};

// What comes in is the nozzle's content when the source starts (the patch's width times two
// cells), then the patch's flux in every substep whose interfaces move with the pouring flow
// (all but the first): from the second frame on each frame adds speed · width / 24 exactly. The
// tank's rest volume holds exactly what came in, and the jet is part of the tank's region from
// the nozzle down.
TEST_P(TestLiquidSources, TheTankGetsThePatchsFluxAndTheJetReachesDown) {
  JetRun run(jetScene(GetParam()));
  const double tank = run.table()[1].rest_volume;  // the box's volume by the Heaviside ramp
  const cpu::Nozzle<2> nozzle = cpu::nozzleOf<2>(run.scene.sources[0], run.state().grid);
  EXPECT_NEAR(nozzle.patchArea(run.state().grid), kPatchWidth, 1e-15);
  EXPECT_NEAR(nozzle.wall_radius, kPatchWidth / 2, 1e-15);
  const double per_frame = kSpeed * kPatchWidth / 24;
  double before = 0.0;
  for (int f = 1; f <= 6; ++f) {
    const FrameStats stats = run.frame();
    const double added = stats.diagnostics.at("liquid_sources.volume_added.jet");
    EXPECT_EQ(added, stats.diagnostics.at("liquid_sources.volume_added"));
    if (f == 1) {
      // The nozzle's content by the Heaviside ramp, to a tenth of a cell, and the flux of the
      // frame's substeps but its first.
      const double content = kPatchWidth * kNozzleDepth, flux = added - content;
      EXPECT_GT(flux, -0.1 * kPatchWidth / 48);
      EXPECT_LT(flux, per_frame * (stats.substeps - 1) / stats.substeps + 0.1 * kPatchWidth / 48);
    } else {
      EXPECT_NEAR(added - before, per_frame, 1e-15) << "frame " << f;
    }
    EXPECT_NEAR(run.table()[1].rest_volume, tank + added, 1e-12) << "frame " << f;
    before = added;
  }
  // After 0.25 s a free fall from the nozzle would have taken the front 1·t + g t²/2 = 0.56 m
  // down; the air holds back the jet's head: the axis is the tank's from the top down to
  // y = 0.7, and the air's beside the jet.
  const auto& in = run.state().interfaces;
  const Grid<2>& grid = run.state().grid;
  for (double y = 0.7; y < 1.0; y += 0.05)
    EXPECT_EQ(in.chi(grid.cellContaining(Vec<2>(0.5, y))), 1) << "y = " << y;
  EXPECT_EQ(in.chi(grid.cellContaining(Vec<2>(0.3, 0.8))), 0);
}

// The levelset tracker with its volume correction holds the tank at its rest volume: the
// liquid measured in the box is what came in, within issue #17's 0.5% at every frame.
TEST(TestLiquidSourcesVolume, TheLevelSetVolumeCorrectionHoldsThePouredVolume) {
  json doc = jetScene("levelset");
  doc["method"]["levelset"] = {{"volume_correction", true}};
  JetRun run(doc);
  const double tank = run.table()[1].rest_volume;
  for (int f = 1; f <= 6; ++f) {
    const FrameStats stats = run.frame();
    const double added = stats.diagnostics.at("liquid_sources.volume_added");
    EXPECT_NEAR(run.volume(1) - tank, added, 0.005 * added) << "frame " << f;
  }
}

// A source that stops at 0.1 s: from then on nothing comes in. With levelset the air comes in
// through the open top behind the jet's tail, which falls away; mlsls keeps the tail at the top
// (its particles leave no side to take: docs/method.md, liquid sources).
TEST_P(TestLiquidSources, TheInflowStopsOnTime) {
  JetRun run(jetScene(GetParam(), {{"stop", 0.1}}));
  run.frame();
  run.frame();
  run.frame();  // t = 0.125
  const double rest = run.table()[1].rest_volume;
  const double added = run.frame().diagnostics.at("liquid_sources.volume_added");
  EXPECT_EQ(run.table()[1].rest_volume, rest);
  // Poured from the second substep (about 0.01 s long) through the one after the stop.
  EXPECT_GT(added, kPatchWidth * (kNozzleDepth + kSpeed * 0.085));
  EXPECT_LT(added, kPatchWidth * (kNozzleDepth + kSpeed * 0.115));
  run.frame();
  EXPECT_EQ(run.table()[1].rest_volume, rest);
  EXPECT_EQ(run.frame().diagnostics.at("liquid_sources.volume_added"), added);
  if (GetParam() != "levelset") return;
  // t = 0.25: the tail has fallen for 0.15 s at over 1 m/s, 7 cells and more.
  for (int j = 44; j < 48; ++j) EXPECT_EQ(run.state().interfaces.chi(Index<2>(24, j)), 0) << j;
}

// With the split on, the falling jet becomes a region of its own (a split in the first
// frame); the source then feeds that region, the piece of its liquid at the nozzle, instead of
// making the tank's liquid there split and merge again every substep.
TEST_P(TestLiquidSources, AJetMadeARegionByTheSplitIsFedWithoutChurn) {
  json doc = jetScene(GetParam());
  doc["method"]["topology"] = {{"split", true}};
  JetRun run(doc);
  std::size_t events = 0;
  double tank = 0.0, jet = 0.0;
  for (int f = 1; f <= 4; ++f) {
    events += run.frame().events.size();
    const int id = run.table().find("tank.1");
    ASSERT_GT(id, 1) << "frame " << f;
    if (f > 1) {
      EXPECT_EQ(run.table()[1].rest_volume, tank) << "frame " << f;
      EXPECT_NEAR(run.table()[id].rest_volume - jet, kSpeed * kPatchWidth / 24, 1e-12);
    }
    tank = run.table()[1].rest_volume;
    jet = run.table()[id].rest_volume;
  }
  EXPECT_LE(events, 2u);  // the split of frame 1 (and a fragment, were there one)
}

// A checkpoint taken while the jet pours resumes with the poured volume and the started nozzle:
// the next frame is the same bit for bit.
TEST_P(TestLiquidSources, ACheckpointResumesThePour) {
  const json doc = jetScene(GetParam());
  JetRun first(doc);
  first.frame();
  first.frame();
  const std::vector<char> saved = first.pipeline.simulation.saveState();
  JetRun second(doc);
  second.pipeline.simulation.loadState(saved);
  const FrameStats a = first.frame(), b = second.frame();
  EXPECT_EQ(a.diagnostics.at("liquid_sources.volume_added"),
            b.diagnostics.at("liquid_sources.volume_added"));
  for (int id = 0; id < 2; ++id) EXPECT_EQ(first.volume(id), second.volume(id)) << id;
  EXPECT_EQ(first.table()[1].rest_volume, second.table()[1].rest_volume);
}

INSTANTIATE_TEST_SUITE_P(BothTrackers, TestLiquidSources, ::testing::Values("mlsls", "levelset"),
                         [](const auto& tracker) { return tracker.param; });

// In 3D, a round jet through the side x- of a box: the patch is the faces whose centres lie in
// the disk (r = 3 cells about (y, z) = (9.6, 8) cells: 28 faces, counted by hand, against
// π·9 = 28.3), and the tank's rest volume grows by their flux.
TEST(TestLiquidSources3D, ARoundJetPoursThroughItsDisk) {
  json doc = {{"dimension", 3},
              {"domain", {{"size", {1.0, 1.0, 1.0}}, {"resolution", 16}}},
              {"time", {{"fps", 48}, {"frames", 2}}},
              {"gravity", {0.0, -9.81, 0.0}},
              {"phases",
               {{"water", {{"kind", "liquid"}, {"density", 1000}}},
                {"air", {{"kind", "gas"}, {"density", 1.2}}}}},
              {"ambient", {{"name", "air"}, {"phase", "air"}}},
              {"regions",
               {{{"name", "tank"},
                 {"phase", "water"},
                 {"shape", {{"type", "box"}, {"min", {0, 0, 0}}, {"max", {1, 0.25, 1}}}}}}},
              {"boundary", {{"y+", "open"}}},
              {"sources",
               {{{"name", "side_jet"},
                 {"region", "tank"},
                 {"side", "x-"},
                 {"centre", {0.6, 0.5}},
                 {"radius", 3.0 / 16},
                 {"speed", 2.0}}}}};
  const Scene scene = parseScene(doc, "t");
  Pipeline<3> pipeline(scene, Device::kCpu);
  const Grid<3>& grid = pipeline.simulation.state().grid;
  const cpu::Nozzle<3> nozzle = cpu::nozzleOf<3>(scene.sources[0], grid);
  const double face = 1.0 / 256;
  EXPECT_NEAR(nozzle.patchArea(grid), 28 * face, 1e-15);
  EXPECT_NEAR(kPi * nozzle.wall_radius * nozzle.wall_radius, 28 * face, 1e-15);
  const FrameStats first = pipeline.simulation.advanceFrame();
  const FrameStats second = pipeline.simulation.advanceFrame();
  const double added = second.diagnostics.at("liquid_sources.volume_added.side_jet");
  // The first frame: the nozzle's content (to 15% of a layer of cells); the second, the flux.
  const double content = first.diagnostics.at("liquid_sources.volume_added.side_jet") -
                         2.0 * 28 * face * (1.0 / 48) * (first.substeps - 1) / first.substeps;
  EXPECT_NEAR(content, 28 * face * (2.0 / 16), 0.15 * 28 * face / 16);
  EXPECT_NEAR(added - first.diagnostics.at("liquid_sources.volume_added.side_jet"),
              2.0 * 28 * face / 48, 1e-15);
  const auto& state = pipeline.simulation.state();
  EXPECT_NEAR(state.interfaces.table[1].rest_volume, 0.25 + added, 1e-12);
  // The jet has left the nozzle (2 cells deep) by 2 m/s · 1/24 s = 1.3 cells: liquid at the
  // centre of the third cell from the wall on its axis.
  EXPECT_EQ(state.interfaces.chi(grid.cellContaining(Vec<3>(2.5 / 16, 0.6, 0.5))), 1);
}

}  // namespace
}  // namespace bubblesim
