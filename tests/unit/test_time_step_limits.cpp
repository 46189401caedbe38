#include <gtest/gtest.h>

#include <cmath>
#include <limits>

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

// The one-pass limit is the pairwise one: every pair of rows, each with its k (two emitters of
// bubbles of three gases in a tank of two liquids, so every kind of pair is there).
TEST(TestTimeStepLimits, CapillaryLimitIsTheLightestPairsOfEveryKind) {
  nlohmann::json doc = testing::bubbleScene2D();
  doc["phases"]["oil"] = {{"kind", "liquid"}, {"density", 800}};
  doc["phases"]["helium"] = {{"kind", "gas"}, {"density", 0.17}};
  doc["phases"]["steam"] = {{"kind", "gas"}, {"density", 0.6}};
  for (const char* gas : {"helium", "steam"})
    doc["emitters"].push_back({{"name", std::string("e_") + gas},
                               {"phase", gas},
                               {"box", {{"min", {0.2, 0.1}}, {"max", {0.8, 0.2}}}},
                               {"rate", 1},
                               {"radius", 0.05}});
  doc["regions"].push_back(nlohmann::json::parse(
      R"({"name": "slick", "phase": "oil", "shape": {"type": "circle", "center": [0.85, 0.85], "radius": 0.1}})"));
  const Scene scene = parseScene(doc, "t");
  const RegionTable table = regionsOfTheRun(scene);
  ASSERT_EQ(table.size(), 7);
  const double dx = 0.01, gamma = 0.07;
  for (const bool with_gases : {true, false}) {
    RegionTable rows = table;
    if (!with_gases)  // liquids and one gas: no film
      for (int i = 3; i < rows.size(); ++i) rows[i].kind = PhaseKind::kLiquid;
    double pairwise = std::numeric_limits<double>::infinity();
    for (int i = 0; i < rows.size(); ++i)
      for (int j = i + 1; j < rows.size(); ++j) {
        const double k = rows[i].kind == PhaseKind::kGas && rows[j].kind == PhaseKind::kGas ? 2 : 1;
        pairwise = std::min(pairwise, std::sqrt((rows[i].density + rows[j].density) * dx * dx * dx /
                                                (4.0 * kPi * k * gamma)));
      }
    EXPECT_EQ(capillaryLimit(rows, gamma, dx).dt, pairwise) << with_gases;
  }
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

// The film's explicit limit at its start: half a spacing for the Marangoni wave sqrt(2R̄TΓ/(ρη)),
// and sqrt(0.1 s/|g|) under gravity; a scene whose film needs more substeps than it allows is
// rejected at /time/max_substeps, naming the film.
TEST(TestTimeStepLimits, TheFilmsLimitAtTheStartAndTheRejection) {
  nlohmann::json doc = testing::bubbleScene2D();
  doc["gravity"] = {0.0, 0.0};
  doc["interfacial_flow"] = {{"thickness", 1e-6}, {"surfactant", 1e-6}, {"spacing", 0.5}};
  const Scene scene = parseScene(doc, "t");
  const double s = 0.5 * scene.domain.dx, rt = 8.314462618 * 293.15;
  const double c = std::sqrt(2.0 * rt * 1e-6 / (1000.0 * 1e-6));
  const TimeStepLimit film = filmStartLimit(scene);
  EXPECT_EQ(film.name, "film");
  EXPECT_NEAR(film.dt, 0.5 * s / c, 1e-15);
  doc["gravity"] = {0.0, -9.81};
  doc["interfacial_flow"]["surfactant"] = 0.0;
  EXPECT_NEAR(filmStartLimit(parseScene(doc, "t")).dt, std::sqrt(0.1 * s / 9.81), 1e-15);
  doc["interfacial_flow"]["surfactant"] = 1e-6;
  doc["time"] = {{"fps", 24}, {"max_substeps", 10}};
  try {
    requireFeasibleSubsteps(parseScene(doc, "t"));
    FAIL() << "expected a SceneError";
  } catch (const SceneError& e) {
    EXPECT_EQ(e.where(), "/time/max_substeps");
    EXPECT_NE(std::string(e.what()).find("the film limit"), std::string::npos);
  }
  EXPECT_FALSE(std::isfinite(filmStartLimit(parseScene(testing::bubbleScene2D(), "t")).dt));
}

}  // namespace bubblesim
