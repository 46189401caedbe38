#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "apps/pipeline/initial_state.h"
#include "core/scene/scene_parser.h"
#include "core/sim/region_loss.h"
#include "core/sim/simulation.h"
#include "core/sim/stage_plan.h"
#include "tests/unit/scene_fixtures.h"

namespace bubblesim {
namespace {

// A stage with a fixed limit that records the substeps it was given.
// Records each substep's dt; its limit for substep k is limits[k], the last one from then on.
class RecordingStage : public Stage<2> {
 public:
  RecordingStage(std::vector<double> limits, std::vector<double>* steps)
      : limits_(std::move(limits)), steps_(steps) {}
  RecordingStage(double limit, std::vector<double>* steps)
      : RecordingStage(std::vector<double>{limit}, steps) {}
  std::string name() const override { return "recording"; }
  TimeStepLimit limit(const SimState<2>&) const override {
    return {limits_[std::min(steps_->size(), limits_.size() - 1)], "test_limit"};
  }
  void run(SimState<2>&, double dt) override { steps_->push_back(dt); }

 private:
  std::vector<double> limits_;
  std::vector<double>* steps_;
};

// Writes NaN into the velocity on its first run.
class BlowUpStage : public Stage<2> {
 public:
  std::string name() const override { return "blow_up"; }
  void run(SimState<2>& s, double) override {
    s.velocity.component(0)[3] = std::numeric_limits<float>::quiet_NaN();
  }
};

// Empties region 1 (every stored cell far outside) on its first run, under a given name; as
// the topology stage does with a merge when `records` (each change an event).
class EmptyingStage : public Stage<2> {
 public:
  explicit EmptyingStage(std::string name, bool records = false)
      : name_(std::move(name)), records_(records) {}
  std::string name() const override { return name_; }
  bool recordsRegionChanges() const override { return records_; }
  void run(SimState<2>& s, double) override {
    RegionalLevelSet<2>& phi = s.interfaces.phi[1];
    for (std::size_t n = 0; n < phi.storedCells(); ++n) phi.setStored(n, 1e9f);
  }

 private:
  std::string name_;
  bool records_;
};

}  // namespace

TEST(TestSimulation, ARegionLostWithoutATopologyEventIsReportedWithFrameAndStage) {
  const Scene scene = parseScene(testing::bubbleScene2D(), "t");  // a circle of 6.4 cells
  Simulation<2> sim(scene, makeInitialState<2>(scene));
  sim.addStage(std::make_unique<EmptyingStage>("particle_to_grid"));
  try {
    sim.advanceFrame();
    FAIL() << "expected a NumericalError";
  } catch (const NumericalError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("frame 1, stage \"particle_to_grid\""), std::string::npos) << what;
    EXPECT_NE(what.find("region \"bubble\" lost 100%"), std::string::npos) << what;
  }
}

TEST(TestSimulation, TheTopologyStageMayRemoveARegion) {
  const Scene scene = parseScene(testing::bubbleScene2D(), "t");
  Simulation<2> sim(scene, makeInitialState<2>(scene));
  sim.addStage(std::make_unique<EmptyingStage>(stageName(StageId::kTopology), true));
  EXPECT_NO_THROW(sim.advanceFrame());
}

TEST(TestSimulation, OnlyRegionsWiderThanTheBandAreCheckedForLoss) {
  const double cell = 0.01 * 0.01;
  const RegionSize ambient{1.0, true};
  const RegionSize checked{64 * cell, true};  // kCheckedRegionCells^2 cells, a deep interior
  auto lost = [&](RegionSize before, double after_volume, int dimension = 2) {
    return firstLostRegion({ambient, before}, {ambient, {after_volume, false}}, cell, dimension)
        .region;
  };
  // Region 1 loses 51%: reported; 49%: not.
  EXPECT_EQ(lost(checked, 0.49 * checked.volume), 1);
  EXPECT_EQ(lost(checked, 0.51 * checked.volume), -1);
  // Under 64 cells, or no cell deeper than the band (a sheet, a filament): not checked.
  EXPECT_EQ(lost({0.99 * checked.volume, true}, 0.0), -1);
  EXPECT_EQ(lost({1000 * cell, false}, 0.0), -1);
  // The ambient, or a region new after the stage: not compared.
  EXPECT_EQ(firstLostRegion({ambient}, {{0.0, false}, {0.0, false}}, cell, 2).region, -1);
  EXPECT_EQ(firstLostRegion({ambient, checked}, {ambient, checked, {0.0, false}}, cell, 2).region,
            -1);
  // In 3D a region needs 512 cells.
  EXPECT_EQ(lost({511 * cell, true}, 0.0, 3), -1);
  EXPECT_EQ(lost({512 * cell, true}, 0.0, 3), 1);
}

TEST(TestSimulation, WithoutStagesAFrameIsOneSubstep) {
  const Scene scene = parseScene(testing::bubbleScene2D(), "t");
  Simulation<2> sim(scene, makeInitialState<2>(scene));
  const FrameStats f = sim.advanceFrame();
  EXPECT_EQ(f.frame, 1);
  EXPECT_EQ(f.substeps, 1);
  EXPECT_EQ(f.dt_limit, "frame");
  EXPECT_DOUBLE_EQ(f.time, 1.0 / 24);
  EXPECT_TRUE(f.stage_seconds.empty());
}

TEST(TestSimulation, SubstepsFollowTheTightestLimitAndLandOnTheFrame) {
  nlohmann::json doc = testing::bubbleScene2D();
  doc["time"] = {{"fps", 10}};
  const Scene scene = parseScene(doc, "t");
  std::vector<double> steps;
  Simulation<2> sim(scene, makeInitialState<2>(scene));
  sim.addStage(std::make_unique<RecordingStage>(0.03, &steps));
  const FrameStats f1 = sim.advanceFrame();
  ASSERT_EQ(steps.size(), 4u);  // 0.03 + 0.03 + 0.03 + 0.01
  EXPECT_DOUBLE_EQ(steps[0], 0.03);
  EXPECT_NEAR(steps[3], 0.01, 1e-12);
  EXPECT_EQ(f1.substeps, 4);
  EXPECT_EQ(f1.dt_limit, "test_limit");
  EXPECT_EQ(f1.stage_seconds.count("recording"), 1u);
  EXPECT_DOUBLE_EQ(f1.time, 0.1);  // exactly on the frame boundary
  const FrameStats f2 = sim.advanceFrame();
  EXPECT_DOUBLE_EQ(f2.time, 0.2);
  EXPECT_EQ(sim.state().frame, 2);
}

TEST(TestSimulation, TooManySubstepsFailTheFrameAtTheCap) {
  nlohmann::json doc = testing::bubbleScene2D();
  doc["time"] = {{"fps", 1}, {"max_substeps", 5}};
  const Scene scene = parseScene(doc, "t");
  std::vector<double> steps;
  Simulation<2> sim(scene, makeInitialState<2>(scene));
  sim.addStage(std::make_unique<RecordingStage>(0.1, &steps));
  try {
    sim.advanceFrame();
    FAIL() << "expected a NumericalError";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("/time/max_substeps"), std::string::npos) << e.what();
  }
  EXPECT_EQ(steps.size(), 5u);  // the frame needs 10 substeps of 0.1 s: it fails at the cap
}

TEST(TestSimulation, ABriefTightLimitDoesNotFailAFrameThatFitsTheCap) {
  nlohmann::json doc = testing::bubbleScene2D();
  doc["time"] = {{"fps", 1}, {"max_substeps", 5}};
  const Scene scene = parseScene(doc, "t");
  std::vector<double> steps;
  Simulation<2> sim(scene, makeInitialState<2>(scene));
  // dt 0.01 s for one substep (alone it would need 100 per frame), then 0.5 s.
  sim.addStage(std::make_unique<RecordingStage>(std::vector<double>{0.01, 0.5}, &steps));
  sim.advanceFrame();
  EXPECT_EQ(steps.size(), 3u);  // 0.01 + 0.5 + 0.49
}

TEST(TestSimulation, NanIsReportedWithFrameAndStage) {
  const Scene scene = parseScene(testing::bubbleScene2D(), "t");
  Simulation<2> sim(scene, makeInitialState<2>(scene));
  sim.addStage(std::make_unique<BlowUpStage>());
  try {
    sim.advanceFrame();
    FAIL() << "expected a NumericalError";
  } catch (const NumericalError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("frame 1"), std::string::npos) << what;
    EXPECT_NE(what.find("\"blow_up\""), std::string::npos) << what;
    EXPECT_NE(what.find("velocity"), std::string::npos) << what;
  }
}

TEST(TestSimulation, StopFlagInterruptsBeforeTheNextSubstep) {
  const Scene scene = parseScene(testing::bubbleScene2D(), "t");
  std::vector<double> steps;
  Simulation<2> sim(scene, makeInitialState<2>(scene));
  sim.addStage(std::make_unique<RecordingStage>(0.001, &steps));
  std::atomic<bool> stop{true};
  const FrameStats f = sim.advanceFrame(&stop);
  EXPECT_TRUE(f.interrupted);
  EXPECT_TRUE(steps.empty());
  EXPECT_EQ(sim.state().frame, 0);
}

TEST(TestSimulation, AdvectiveLimitBindsWhenTheFluidMoves) {
  nlohmann::json doc = testing::bubbleScene2D();
  doc["time"] = {{"fps", 1}, {"cfl", 0.5}, {"max_substeps", 1000}};
  const Scene scene = parseScene(doc, "t");
  SimState<2> st = makeInitialState<2>(scene);
  st.velocity.component(0)[0] = 2.0f;  // dt = 0.5 * (1/32) / 2
  Simulation<2> sim(scene, std::move(st));
  const FrameStats f = sim.advanceFrame();
  EXPECT_EQ(f.dt_limit, "cfl");
  EXPECT_EQ(f.substeps, static_cast<int>(std::ceil(1.0 / (0.5 / 32 / 2))));
}

}  // namespace bubblesim
