#include <gtest/gtest.h>

#include <cmath>

#include "apps/pipeline/initial_state.h"
#include "core/regions/region_statistics.h"
#include "core/scene/scene_error.h"
#include "core/scene/scene_parser.h"
#include "core/sim/simulation.h"
#include "cpu/flow/advection.h"
#include "cpu/flow/prescribed_velocity.h"
#include "cpu/tracking/levelset_tracker.h"
#include "tests/unit/scene_fixtures.h"

namespace bubblesim {
namespace {

VelocityFieldSpec field(const std::string& x, const std::string& y, const std::string& z = "0") {
  VelocityFieldSpec f;
  f.expressions = {x, y, z};
  f.pointers = {"/velocity/prescribed/x", "/velocity/prescribed/y", "/velocity/prescribed/z"};
  return f;
}

}  // namespace

TEST(TestPrescribedVelocity, SetsEveryFaceToTheExpressionAtTheSubstepMidpoint) {
  const Scene scene = parseScene(testing::bubbleScene2D(), "t");
  SimState<2> state = makeInitialState<2>(scene);
  state.time = 0.25;
  // The speed bound sqrt(max|u_x|² + max|u_y|²) = 1.25 (3 + t) (u_x and u_y largest on x = 1
  // and y = 1) grows during a substep, linearly.
  cpu::PrescribedVelocity<2> stage(field("1 + 2*x + t", "0.75*(3 + t)*y"), 1.0,
                                   /*frame_seconds=*/1.0);
  const Grid<2>& g = state.grid;
  const double dx = g.dx();
  // The limit holds the CFL at the substep's midpoint, where the field is sampled (a shortened
  // substep is checked again, so it may end a little below the CFL).
  const auto cellsAtMidpoint = [&](double step) {
    return step * 1.25 * (3 + state.time + 0.5 * step) / dx;
  };
  TimeStepLimit l = stage.limit(state);
  EXPECT_EQ(l.name, "cfl");
  EXPECT_LE(cellsAtMidpoint(l.dt), 1 + 1e-9);
  EXPECT_GT(cellsAtMidpoint(l.dt), 1 - 1e-4);

  const double dt = 0.1;  // not the limit's: run() samples its own midpoint
  stage.run(state, dt);
  const double tm = 0.25 + 0.5 * dt;
  for (int a = 0; a < 2; ++a)
    for (std::size_t n = 0; n < g.faceCount(a); ++n) {
      const Vec<2> x = g.faceCenter(a, g.faceFromLinear(a, n));
      const double expected = a == 0 ? 1 + 2 * x[0] + tm : 0.75 * (3 + tm) * x[1];
      ASSERT_FLOAT_EQ(state.velocity.component(a)[n], static_cast<float>(expected))
          << "axis " << a << " face " << n;
    }
  EXPECT_NEAR(stage.diagnostics().at("cells_per_substep"), 1.25 * 3.3 * dt / dx, 1e-6);

  // One midpoint known: its maximum is the guess, the check at the new midpoint corrects it.
  state.time += dt;  // as Simulation<D> advances it: 0.35
  l = stage.limit(state);
  EXPECT_LE(cellsAtMidpoint(l.dt), 1 + 1e-9);
  EXPECT_GT(cellsAtMidpoint(l.dt), 1 - 1e-4);
  stage.run(state, dt);  // midpoint 0.4
  // Two midpoints predict the linear growth exactly: one sampling, which run() then uses.
  state.time += dt;  // 0.45
  l = stage.limit(state);
  EXPECT_NEAR(cellsAtMidpoint(l.dt), 1.0, 1e-9);
  stage.run(state, l.dt);
  EXPECT_EQ(stage.diagnostics().at("samplings"), 1.0);
  EXPECT_NEAR(stage.diagnostics().at("cells_per_substep"), 1.0, 1e-6);
  const Vec<2> x = g.faceCenter(0, Index<2>(g.resolution()[0], 3));
  EXPECT_FLOAT_EQ(state.velocity.face(0, Index<2>(g.resolution()[0], 3)),
                  static_cast<float>(1 + 2 * x[0] + state.time + 0.5 * l.dt));
}

TEST(TestPrescribedVelocity, SteadyAndThreeDimensionalFields) {
  const Scene scene = parseScene(testing::bathScene3D(), "t");
  SimState<3> state = makeInitialState<3>(scene);
  cpu::PrescribedVelocity<3> stage(field("0", "0", "z"), 0.5, 1.0 / 24);
  EXPECT_NEAR(stage.limit(state).dt, 0.5 * state.grid.dx() / 1.0, 1e-12);  // max z = 1
  stage.run(state, 0.01);
  const Grid<3>& g = state.grid;
  for (std::size_t n = 0; n < g.faceCount(2); ++n)
    ASSERT_FLOAT_EQ(state.velocity.component(2)[n],
                    static_cast<float>(g.faceCenter(2, g.faceFromLinear(2, n))[2]));
  EXPECT_EQ(state.velocity.maxAbsComponent(), 1.0);  // x and y components stay 0
  cpu::PrescribedVelocity<3> still(field("0", "0", "0"), 1.0, 1.0 / 24);
  EXPECT_FALSE(std::isfinite(still.limit(state).dt));  // nothing moves: no limit
}

TEST(TestPrescribedVelocity, NonFiniteValuesInsideTheDomainFailTheFrame) {
  const Scene scene = parseScene(testing::bubbleScene2D(), "t");
  SimState<2> state = makeInitialState<2>(scene);
  // Finite at the centre (the parse-time check), NaN left of x = 0.5.
  cpu::PrescribedVelocity<2> stage(field("sqrt(x - 0.5) * t", "0"), 1.0, 1.0 / 24);
  try {
    stage.run(state, 0.1);
    FAIL() << "expected a NumericalError";
  } catch (const NumericalError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("/velocity/prescribed/x"), std::string::npos) << what;
    EXPECT_NE(what.find("sqrt(x - 0.5) * t"), std::string::npos) << what;
  }
  MacField<2> u(state.grid);
  EXPECT_THROW(cpu::fillVelocity(field("0", "1/(y - 0.5)"), 0.0, u), SceneError);
}

// A constant prescribed velocity carries a level-set circle along: after time T its centroid has
// moved by u·T (the trackers' midpoint backtrace is exact for a constant field).
TEST(TestPrescribedVelocity, TranslatesALevelSetCircle) {
  nlohmann::json doc = testing::bubbleScene2D();
  doc["domain"]["resolution"] = 64;
  doc["regions"][0]["shape"]["center"] = {0.3, 0.4};
  doc["velocity"] = {{"prescribed", {{"x", "0.5"}, {"y", "0.25"}}}};
  doc["time"] = {{"fps", 10}, {"frames", 8}};
  const Scene scene = parseScene(doc, "t");
  Simulation<2> sim(scene, makeInitialState<2>(scene));
  sim.addStage(std::make_unique<cpu::PrescribedVelocity<2>>(*scene.velocity.prescribed,
                                                            scene.time.cfl, 1.0 / scene.time.fps));
  sim.addStage(std::make_unique<cpu::LevelSetAdvection<2>>(AdvectionScheme::kMacCormack));
  sim.addStage(std::make_unique<cpu::LevelSetRedistance<2>>(/*volume_correction=*/false));
  const double area0 = regionStatistics(sim.state().interfaces, sim.state().velocity)[1].volume;
  FrameStats last;
  for (int f = 0; f < scene.time.frames; ++f) last = sim.advanceFrame();
  EXPECT_EQ(last.dt_limit, "cfl");
  const double dx = sim.state().grid.dx();
  const auto stats = regionStatistics(sim.state().interfaces, sim.state().velocity)[1];
  EXPECT_NEAR(stats.centroid[0], 0.3 + 0.5 * 0.8, 0.1 * dx);
  EXPECT_NEAR(stats.centroid[1], 0.4 + 0.25 * 0.8, 0.1 * dx);
  EXPECT_NEAR(stats.volume / area0, 1.0, 0.02);
}

}  // namespace bubblesim
