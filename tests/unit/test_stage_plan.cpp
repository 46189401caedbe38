#include <gtest/gtest.h>

#include <algorithm>

#include "core/scene/scene_parser.h"
#include "core/sim/stage_plan.h"
#include "tests/unit/scene_fixtures.h"

namespace bubblesim {
namespace {

bool has(const std::vector<PlannedStage>& plan, const std::string& name) {
  return std::any_of(plan.begin(), plan.end(),
                     [&](const PlannedStage& s) { return s.name == name; });
}

std::vector<std::string> names(const std::vector<PlannedStage>& plan) {
  std::vector<std::string> out;
  for (const PlannedStage& s : plan) out.push_back(s.name);
  return out;
}

}  // namespace

TEST(TestStagePlan, OnlyWhatTheSceneRequires) {
  nlohmann::json doc = testing::bubbleScene2D();
  doc["gravity"] = {0, 0};
  auto plan = planStages(parseScene(doc, "t"));
  EXPECT_TRUE(plan.empty());  // no gravity, no surface tension: nothing drives a flow

  doc["surface_tension"] = 0.07;
  plan = planStages(parseScene(doc, "t"));
  EXPECT_TRUE(has(plan, "advect_interfaces"));
  EXPECT_TRUE(has(plan, "projection"));
  EXPECT_TRUE(has(plan, "interface_curvature"));
  EXPECT_FALSE(has(plan, "viscosity"));

  doc["surface_tension"] = 0.0;
  doc["gravity"] = {0, -9.81};
  plan = planStages(parseScene(doc, "t"));
  EXPECT_TRUE(has(plan, "projection"));
  EXPECT_FALSE(has(plan, "interface_curvature"));  // no surface tension: no curvature

  doc["phases"]["water"]["viscosity"] = 1e-3;
  plan = planStages(parseScene(doc, "t"));
  ASSERT_TRUE(has(plan, "viscosity"));
  // Pipeline order: advect u, viscosity, projection (docs/method.md §5).
  std::vector<std::string> names;
  for (const PlannedStage& s : plan) names.push_back(s.name);
  const auto at = [&](const char* n) {
    return std::find(names.begin(), names.end(), n) - names.begin();
  };
  EXPECT_LT(at("advect_velocity"), at("viscosity"));
  EXPECT_LT(at("viscosity"), at("projection"));
}

TEST(TestStagePlan, MlslsTrackerPlansParticleStagesAndMlsCurvature) {
  nlohmann::json doc = testing::bubbleScene2D();
  doc["method"] = {{"tracker", "mlsls"}};
  doc["surface_tension"] = 0.07;
  const Scene scene = parseScene(doc, "t");
  std::vector<std::string> names;
  for (const PlannedStage& s : planStages(scene)) names.push_back(s.name);
  const std::vector<std::string> expected = {"advect_interfaces", "particle_to_grid",
                                             "grid_to_particle",  "interface_curvature",
                                             "advect_velocity",   "projection"};
  EXPECT_EQ(names, expected);
}

TEST(TestStagePlan, LevelSetTrackerPlansRedistanceAndPlanNamesAreTheTables) {
  nlohmann::json doc = testing::bubbleScene2D();
  doc["method"] = {{"tracker", "levelset"}};
  doc["surface_tension"] = 0.07;
  doc["phases"]["air"]["viscosity"] = 1e-5;
  const std::vector<PlannedStage> plan = planStages(parseScene(doc, "t"));
  EXPECT_EQ(names(plan), (std::vector<std::string>{"advect_interfaces", "redistance",
                                                   "interface_curvature", "advect_velocity",
                                                   "viscosity", "projection"}));
  for (const PlannedStage& s : plan) EXPECT_EQ(s.name, stageName(s.id));
  EXPECT_TRUE(plansStage(parseScene(doc, "t"), StageId::kRedistance));
  EXPECT_FALSE(plansStage(parseScene(doc, "t"), StageId::kParticleToGrid));
}

TEST(TestStagePlan, PrescribedVelocityReplacesTheSolve) {
  nlohmann::json doc = testing::bubbleScene2D();
  doc["velocity"] = {{"prescribed", {{"x", "1"}}}};
  doc["surface_tension"] = 0.07;
  doc["phases"]["water"]["viscosity"] = 1e-3;
  // Gravity, surface tension and viscosity do not matter: nothing is solved, only tracked.
  EXPECT_EQ(names(planStages(parseScene(doc, "t"))),
            (std::vector<std::string>{"prescribed_velocity", "advect_interfaces",
                                      "particle_to_grid", "grid_to_particle"}));
  doc["gravity"] = {0, 0};
  doc["surface_tension"] = 0;
  EXPECT_EQ(names(planStages(parseScene(doc, "t"))),
            (std::vector<std::string>{"prescribed_velocity", "advect_interfaces",
                                      "particle_to_grid", "grid_to_particle"}));
  doc["regions"] = nlohmann::json::array();  // nothing to track
  EXPECT_EQ(names(planStages(parseScene(doc, "t"))),
            (std::vector<std::string>{"prescribed_velocity"}));
}

TEST(TestStagePlan, InitialVelocityIsMotion) {
  nlohmann::json doc = testing::bubbleScene2D();
  doc["gravity"] = {0, 0};
  doc["velocity"] = {{"initial", {{"x", "y"}}}};
  const auto plan = planStages(parseScene(doc, "t"));
  EXPECT_EQ(names(plan),
            (std::vector<std::string>{"advect_interfaces", "particle_to_grid", "grid_to_particle",
                                      "advect_velocity", "projection"}));
  EXPECT_EQ(plan.back().reason, "/velocity/initial");
}

// Model only what a scene requires: topology runs only where one of its rules can act.
TEST(TestStagePlan, TopologyRunsWhereARuleCanAct) {
  nlohmann::json doc = testing::bubbleScene2D();  // one gas bubble in a liquid: nothing to do
  EXPECT_FALSE(plansStage(parseScene(doc, "t"), StageId::kTopology));
  const auto reason = [&] {
    for (const PlannedStage& s : planStages(parseScene(doc, "t")))
      if (s.id == StageId::kTopology) return s.reason;
    return std::string();
  };
  doc["method"] = {{"topology", {{"split", true}}}};
  EXPECT_EQ(reason(), "pieces of a region become regions");
  doc["method"] = nlohmann::json::object();
  doc["regions"].push_back(nlohmann::json::parse(R"({"name": "drop", "phase": "water",
      "shape": {"type": "circle", "center": [0.2, 0.2], "radius": 0.05}})"));
  EXPECT_EQ(reason(), "regions of one liquid merge on contact");  // drop and the ambient water
  doc["method"] = {{"topology", {{"merge_liquids", false}}}};
  EXPECT_EQ(reason(), "");
  doc["regions"].push_back(nlohmann::json::parse(R"({"name": "other", "phase": "air",
      "shape": {"type": "circle", "center": [0.8, 0.2], "radius": 0.05}})"));
  doc["events"] = nlohmann::json::parse(R"([{"frame": 1, "merge": ["bubble", "other"]}])");
  EXPECT_EQ(reason(), "/events");
}

TEST(TestStagePlan, AmbientAloneNeedsNothing) {
  nlohmann::json doc = testing::bubbleScene2D();
  doc["regions"] = nlohmann::json::array();
  doc["gravity"] = {0, 0};
  EXPECT_TRUE(planStages(parseScene(doc, "t")).empty());
}

}  // namespace bubblesim
