#include <gtest/gtest.h>

#include <cmath>

#include "core/regions/region_table.h"
#include "core/scene/scene_error.h"
#include "core/scene/scene_parser.h"
#include "core/sim/time_step_limits.h"
#include "tests/unit/scene_fixtures.h"

namespace bubblesim {

constexpr double kPi = 3.14159265358979323846;

TEST(TestTimeStepLimits, AdvectiveLimitIsCflCellsPerStep) {
  const TimeStepLimit l = advectiveLimit(0.5, 0.1, 2.0);
  EXPECT_DOUBLE_EQ(l.dt, 0.025);
  EXPECT_EQ(l.name, "cfl");
  EXPECT_TRUE(std::isinf(advectiveLimit(0.5, 0.1, 0.0).dt));
}

TEST(TestTimeStepLimits, CapillaryLimitFollowsBrackbill) {
  const Scene s = parseScene(testing::bubbleScene2D(), "t");
  const RegionTable table(s);
  const double dx = 0.01, gamma = 0.07;
  const TimeStepLimit l = capillaryLimit(table, gamma, dx);
  EXPECT_EQ(l.name, "capillary");
  EXPECT_NEAR(l.dt, std::sqrt((1000.0 + 1.0) * dx * dx * dx / (4 * kPi * gamma)), 1e-15);
  EXPECT_TRUE(std::isinf(capillaryLimit(table, 0.0, dx).dt));
}

TEST(TestTimeStepLimits, GasGasFilmsCountTwice) {
  nlohmann::json doc = testing::bubbleScene2D();
  doc["regions"].push_back(nlohmann::json::parse(
      R"({"name": "b2", "phase": "air", "shape": {"type": "circle", "center": [0.85, 0.85], "radius": 0.1}})"));
  const RegionTable table(parseScene(doc, "t"));
  const double dx = 0.01, gamma = 0.07;
  const double film = std::sqrt((1.0 + 1.0) * dx * dx * dx / (4 * kPi * 2 * gamma));
  EXPECT_NEAR(capillaryLimit(table, gamma, dx).dt, film, 1e-15);
}

TEST(TestTimeStepLimits, SpeedBoundCoversDiagonalFlow) {
  const Grid<2> grid(Vec<2>::Zero(), 0.25, Index<2>(4, 4));
  MacField<2> u(grid);
  u.component(0)[3] = -3.0f;  // the largest x and y components sit on different faces
  u.component(1)[5] = 4.0f;
  EXPECT_DOUBLE_EQ(speedBound(u), 5.0);  // sqrt(3² + 4²), not the largest component 4
  u.component(1)[5] = 0.0f;
  EXPECT_DOUBLE_EQ(speedBound(u), 3.0);  // an axis-aligned flow keeps its full step
}

TEST(TestTimeStepLimits, InfeasibleCapillaryLimitIsASceneError) {
  nlohmann::json doc = testing::bubbleScene2D();
  doc["surface_tension"] = 500.0;
  doc["time"] = {{"fps", 24}, {"max_substeps", 10}};
  try {
    requireFeasibleSubsteps(parseScene(doc, "t"));
    FAIL() << "expected a SceneError";
  } catch (const SceneError& e) {
    EXPECT_EQ(e.where(), "/time/max_substeps");
    EXPECT_NE(std::string(e.what()).find("raise /time/max_substeps to"), std::string::npos);
  }
  doc["time"]["max_substeps"] = 100000;
  EXPECT_NO_THROW(requireFeasibleSubsteps(parseScene(doc, "t")));
  doc["surface_tension"] = 0.0;
  doc["time"]["max_substeps"] = 1;
  EXPECT_NO_THROW(requireFeasibleSubsteps(parseScene(doc, "t")));
}

}  // namespace bubblesim
