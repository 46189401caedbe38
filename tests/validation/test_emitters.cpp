// Bubble emitters (/emitters, cpu/sources/, docs/method.md "Sources") on small scenes of the real
// pipeline, both trackers: bubbles come on schedule as new gas regions inside the liquid, the
// liquid gives up what each takes, a crowded emitter waits for room instead of overlapping, and
// the emission does not depend on the thread count or on a resume.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <string>

#include "apps/pipeline/stage_factory.h"
#include "core/grid/math_constants.h"
#include "cpu/sources/bubble_insertion.h"
#include "tests/validation/pipeline_run.h"

namespace bubblesim {
namespace {

using json = nlohmann::json;

// A tank of water (y < 0.7) under air, 48² of a unit box, 24 fps; an emitter near the bottom.
json tankScene(const std::string& tracker, const json& emitter) {
  return {{"dimension", 2},
          {"domain", {{"size", {1.0, 1.0}}, {"resolution", 48}}},
          {"time", {{"fps", 24}, {"frames", 3}}},
          {"gravity", {0.0, -1.0}},
          {"surface_tension", 0.01},
          {"phases",
           {{"water", {{"kind", "liquid"}, {"density", 1000}}},
            {"air", {{"kind", "gas"}, {"density", 100}}}}},
          {"ambient", {{"name", "sky"}, {"phase", "air"}}},
          {"regions",
           {{{"name", "tank"},
             {"phase", "water"},
             {"shape", {{"type", "box"}, {"min", {0, 0}}, {"max", {1, 0.7}}}}}}},
          {"emitters", json::array({emitter})},
          {"method", {{"tracker", tracker}}}};
}

// Bubbles due at start + k / rate (start: half a frame, so that one bubble is due per frame at
// 24 per second).
json nozzle(double rate, const json& radius) {
  return {
      {"name", "nozzle"}, {"phase", "air"},   {"box", {{"min", {0.2, 0.2}}, {"max", {0.8, 0.3}}}},
      {"rate", rate},     {"radius", radius}, {"start", 0.5 / 24}};
}

using EmitterRun = testing::PipelineRun2D;

class TestEmitters : public ::testing::TestWithParam<std::string> {};

// 24 bubbles per second at 24 fps: one per frame, due at 0.5/24, 1.5/24, 2.5/24 s, each released
// at the end of the substep that reaches its time. Each is a gas region "nozzle.<n>" of about πr²
// (the Heaviside ramp of the exact distance) whose volume the tank gave up, to rounding.
TEST_P(TestEmitters, BubblesComeOnScheduleAsGasRegionsTheLiquidMakesRoomFor) {
  EmitterRun run(tankScene(GetParam(), nozzle(24, 0.06)));
  const double r = 0.06;
  for (int f = 1; f <= 3; ++f) {
    const double tank_before = f == 1 ? 0.7 : run.volume(1);
    const FrameStats stats = run.frame();
    ASSERT_EQ(stats.events.size(), 1u) << "frame " << f;
    const TopologyEvent& e = stats.events[0];
    EXPECT_EQ(e.kind, TopologyKind::kEmit);
    EXPECT_EQ(e.reason, "/emitters/0");
    const int id = 1 + f;
    ASSERT_EQ(e.regions, (std::vector<int>{id, 1}));
    EXPECT_EQ(run.table()[id].name, "nozzle." + std::to_string(f));
    EXPECT_EQ(run.table()[id].kind, PhaseKind::kGas);
    EXPECT_EQ(run.table()[id].parent, -1);
    // The Heaviside ramp of the exact distance: within 2% of πr² at r = 2.9 cells.
    EXPECT_NEAR(e.volumes[0], kPi * r * r, 0.02 * kPi * r * r);
    EXPECT_NEAR(e.volumes[1], e.volumes[0], 1e-12);
    EXPECT_NEAR(run.table()[id].rest_volume, e.volumes[0], 1e-15);
    // Released at the end of the substep that reached (f - 0.5)/24 s: not before, and within a
    // substep after (the frame's substeps are of about equal length).
    const double due = (f - 0.5) / 24.0, substep = 1.0 / 24 / stats.substeps;
    EXPECT_GE(e.time, due);
    EXPECT_LT(e.time - due, 1.5 * substep) << stats.substeps << " substeps";
    // The tank lost what the bubble took, up to the frame's own drift.
    EXPECT_NEAR(run.volume(1), tank_before - e.volumes[0], 0.02 * e.volumes[0]) << "frame " << f;
  }
  if (GetParam() == "mlsls") {  // at least half of n_seed = 8 per cell of the perimeter
    ASSERT_EQ(run.state().particles.size(), 5u);
    const double perimeter_cells = 2 * kPi * r / run.state().grid.dx();
    for (int id = 2; id <= 4; ++id)
      EXPECT_GT(run.state().particles[id].size(), 4 * perimeter_cells) << id;
  }
}

// A box too small for more than a few bubbles and a rate far above what fits: the emitter
// waits (its count falls behind the schedule), and no bubble formed within 2 cells of another:
// their centres are at least 2r + 2Δx apart (less a cell for the frame's motion).
TEST_P(TestEmitters, ACrowdedEmitterWaitsForRoom) {
  json e = nozzle(1000, 0.05);
  e["box"] = {{"min", {0.4, 0.3}}, {"max", {0.6, 0.35}}};
  EmitterRun run(tankScene(GetParam(), e));
  const FrameStats stats = run.frame();
  EXPECT_GE(stats.events.size(), 1u);
  EXPECT_LE(stats.events.size(), 3u);  // 0.2 wide: at most two, three where they rise apart
  EXPECT_EQ(stats.diagnostics.at("emit_bubbles.emitters_waiting"), 1.0);
  const auto rows = regionStatistics(run.state().interfaces, run.state().velocity);
  const double dx = run.state().grid.dx();
  for (int a = 2; a < run.table().size(); ++a)
    for (int b = a + 1; b < run.table().size(); ++b) {
      const double gap = std::hypot(rows[a].centroid[0] - rows[b].centroid[0],
                                    rows[a].centroid[1] - rows[b].centroid[1]);
      EXPECT_GT(gap, 2 * 0.05 + 2 * dx - dx) << a << " " << b;
    }
}

// One thread or two: the same bubbles at the same times, and the same volumes after.
TEST_P(TestEmitters, EmissionDoesNotDependOnTheThreadCount) {
  auto runWith = [&](int threads) {
    const int saved = omp_get_max_threads();
    omp_set_num_threads(threads);
    EmitterRun run(tankScene(GetParam(), nozzle(36, json::array({0.04, 0.07}))));
    std::vector<double> figures;
    for (int f = 1; f <= 2; ++f)
      for (const TopologyEvent& e : run.frame().events) {
        figures.push_back(e.time);
        figures.push_back(e.volumes[0]);
      }
    for (int id = 0; id < run.table().size(); ++id) figures.push_back(run.volume(id));
    omp_set_num_threads(saved);
    return figures;
  };
  const std::vector<double> one = runWith(1);
  // Due at 0.5/24 + k/36 s: 3 bubbles in two frames; then sky, tank and the bubbles.
  EXPECT_EQ(one.size(), 3u * 2u + 5u);
  EXPECT_EQ(one, runWith(2));
}

// A checkpoint between two emissions resumes with the emitter's count: the next frame makes
// the same bubble, with the same name, and the same volumes, bit for bit.
TEST_P(TestEmitters, ACheckpointResumesTheSchedule) {
  const json doc = tankScene(GetParam(), nozzle(24, json::array({0.04, 0.07})));
  EmitterRun first(doc);
  first.frame();
  const std::vector<char> saved = first.pipeline.simulation.saveState();
  EmitterRun second(doc);
  second.pipeline.simulation.loadState(saved);
  ASSERT_EQ(second.table().size(), 3);
  const FrameStats a = first.frame(), b = second.frame();
  ASSERT_EQ(a.events.size(), 1u);
  ASSERT_EQ(b.events.size(), 1u);
  EXPECT_EQ(first.table()[3].name, second.table()[3].name);
  EXPECT_EQ(a.events[0].volumes, b.events[0].volumes);
  for (int id = 0; id < 4; ++id) EXPECT_EQ(first.volume(id), second.volume(id)) << id;
}

// In 3D: a sphere of about 4/3 πr³ (r = 4 cells) in a pool of water, with particles on it under
// mlsls, and the pool gives up the same volume.
TEST_P(TestEmitters, A3DEmitterReleasesSpheres) {
  json doc = {{"dimension", 3},
              {"domain", {{"size", {1.0, 1.0, 1.0}}, {"resolution", 24}}},
              {"time", {{"fps", 24}, {"frames", 1}}},
              {"gravity", {0.0, -1.0, 0.0}},
              {"phases",
               {{"water", {{"kind", "liquid"}, {"density", 1000}}},
                {"air", {{"kind", "gas"}, {"density", 100}}}}},
              {"ambient", {{"name", "pool"}, {"phase", "water"}}},
              {"emitters",
               {{{"name", "nozzle"},
                 {"phase", "air"},
                 {"box", {{"min", {0.4, 0.3, 0.4}}, {"max", {0.6, 0.3, 0.6}}}},
                 {"rate", 1},
                 {"radius", 4.0 / 24}}}},
              {"method", {{"tracker", GetParam()}}}};
  const Scene scene = parseScene(doc, "t");
  Pipeline<3> pipeline(scene, Device::kCpu);
  const FrameStats stats = pipeline.simulation.advanceFrame();
  ASSERT_EQ(stats.events.size(), 1u);
  const TopologyEvent& e = stats.events[0];
  const double r = 4.0 / 24, sphere = 4.0 / 3.0 * kPi * r * r * r;
  EXPECT_EQ(e.regions, (std::vector<int>{1, 0}));
  EXPECT_NEAR(e.volumes[0], sphere, 0.02 * sphere);
  EXPECT_NEAR(e.volumes[1], e.volumes[0], 1e-12);
  const SimState<3>& state = pipeline.simulation.state();
  EXPECT_EQ(state.interfaces.table[1].name, "nozzle.1");
  if (GetParam() == "mlsls") {  // at least half of n_seed = 16 per cell of the sphere's area
    ASSERT_EQ(state.particles.size(), 2u);
    const double area_cells = 4 * kPi * 16.0;  // (r / dx)² = 16
    EXPECT_GT(state.particles[1].size(), 8 * area_cells);
    EXPECT_GT(state.particles[0].size(), 8 * area_cells);  // the pool's side of the surface
  }
}

INSTANTIATE_TEST_SUITE_P(BothTrackers, TestEmitters, ::testing::Values("mlsls", "levelset"),
                         [](const auto& tracker) { return tracker.param; });

// The draws: centres inside the box, radii inside the range, the same for the same key and
// different for another draw or emitter.
TEST(TestBubbleDraw, DrawsStayInTheBoxAndRangeAndDependOnTheirKeyOnly) {
  EmitterSpec e;
  e.min = {0.2, 0.1, 0.0};
  e.max = {0.4, 0.1, 0.0};  // a line of release: y is fixed
  e.radius_min = 0.01;
  e.radius_max = 0.03;
  double smallest = 1, largest = 0;
  for (std::uint64_t k = 0; k < 200; ++k) {
    const cpu::BubbleDraw<2> b = cpu::drawBubble<2>(e, 7, 0, k);
    EXPECT_GE(b.centre[0], 0.2);
    EXPECT_LE(b.centre[0], 0.4);
    EXPECT_EQ(b.centre[1], 0.1);
    EXPECT_GE(b.radius, 0.01);
    EXPECT_LE(b.radius, 0.03);
    smallest = std::min(smallest, b.radius);
    largest = std::max(largest, b.radius);
  }
  EXPECT_LT(smallest, 0.012);
  EXPECT_GT(largest, 0.028);
  const cpu::BubbleDraw<2> a = cpu::drawBubble<2>(e, 7, 0, 5);
  EXPECT_EQ(a.centre, cpu::drawBubble<2>(e, 7, 0, 5).centre);
  EXPECT_NE(a.centre, cpu::drawBubble<2>(e, 7, 1, 5).centre);
  EXPECT_NE(a.centre, cpu::drawBubble<2>(e, 8, 0, 5).centre);
  EXPECT_NE(a.centre, cpu::drawBubble<2>(e, 7, 0, 6).centre);
}

// A bubble forms only inside one liquid with two cells to spare: not across the tank's
// surface, not in the air, not against a wall.
TEST(TestBubbleDraw, ABubbleFitsOnlyInsideOneLiquidWithAMargin) {
  EmitterRun run(tankScene("levelset", nozzle(1, 0.05)));
  const auto& in = run.state().interfaces;
  const Grid<2>& grid = run.state().grid;
  const double dx = grid.dx();
  auto host = [&](double x, double y, double r) {
    return cpu::liquidHost<2>(in, grid, cpu::BubbleDraw<2>{Vec<2>(x, y), r});
  };
  EXPECT_EQ(host(0.5, 0.3, 0.05), 1);
  EXPECT_EQ(host(0.5, 0.7 - 0.05 - 3 * dx, 0.05), 1);
  EXPECT_EQ(host(0.5, 0.7 - 0.05 - 1 * dx, 0.05), -1);  // within two cells of the surface
  EXPECT_EQ(host(0.5, 0.85, 0.05), -1);                 // in the air
  EXPECT_EQ(host(0.05 + 3 * dx, 0.3, 0.05), 1);
  EXPECT_EQ(host(0.05 + 1 * dx, 0.3, 0.05), -1);  // against the wall
}

}  // namespace
}  // namespace bubblesim
