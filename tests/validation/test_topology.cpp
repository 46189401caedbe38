// The topology stage (cpu/topology/, docs/method.md §4 step 4) on small scenes of the real
// pipeline, both trackers: a region of two pieces splits, a fragment under min_fragment_cells is
// removed, a droplet that meets its bath merges, a scripted event merges two bubbles or bursts one,
// and a checkpoint taken after a split resumes with the same regions.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "tests/validation/pipeline_run.h"

namespace bubblesim {
namespace {

using json = nlohmann::json;

json circle(double x, double y, double r) {
  return {{"type", "circle"}, {"center", {x, y}}, {"radius", r}};
}

// Water and air, 32² of a unit box, weak gravity, 2 frames at 24 fps; `ambient` is the phase of
// region 0 ("pool" of water or "air").
json scene2D(const std::string& tracker, const std::string& ambient, const json& regions) {
  return {{"dimension", 2},
          {"domain", {{"size", {1.0, 1.0}}, {"resolution", 32}}},
          {"time", {{"fps", 24}, {"frames", 2}}},
          {"gravity", {0.0, -0.5}},
          {"phases",
           {{"water", {{"kind", "liquid"}, {"density", 1000}}},
            {"air", {{"kind", "gas"}, {"density", 1}}}}},
          {"ambient", {{"name", ambient == "water" ? "pool" : "air"}, {"phase", ambient}}},
          {"regions", regions},
          {"method", {{"tracker", tracker}}}};
}

// Air regions in a pool of water, split on (opt-in).
json bubbleScene(const std::string& tracker, const json& regions) {
  json doc = scene2D(tracker, "water", regions);
  doc["method"]["topology"] = {{"split", true}};
  return doc;
}

using TopologyRun = testing::PipelineRun2D;

class TestTopology : public ::testing::TestWithParam<std::string> {};

// Frame 1 has no event; in frame 2 region 2 merges into region 1 for `reason`: it keeps its row,
// empty and merged into 1, and region 1 holds both volumes within 0.5%.
void expectRegion2MergesIntoRegion1AtFrame2(TopologyRun& run, const std::string& reason) {
  EXPECT_TRUE(run.frame().events.empty());
  const double before = run.volume(1) + run.volume(2);
  const FrameStats stats = run.frame();
  ASSERT_EQ(stats.events.size(), 1u);
  EXPECT_EQ(stats.events[0].kind, TopologyKind::kMerge);
  EXPECT_EQ(stats.events[0].regions, (std::vector<int>{1, 2}));
  EXPECT_EQ(stats.events[0].reason, reason);
  EXPECT_EQ(run.table()[2].merged_into, 1);
  EXPECT_FALSE(run.table()[2].active());
  EXPECT_NEAR(run.volume(1) / before, 1.0, 0.005);
  EXPECT_EQ(run.volume(2), 0.0);
  if (!run.state().particles.empty()) {
    EXPECT_TRUE(run.state().particles[2].empty());
  }
}

// A dumbbell (two discs of R = 0.12 joined by a neck 0.06 wide, 64²) in a divergence-free flow
// that squeezes its neck: u = (a w tanh(s), −a (y − ½) sech² s), s = (x − ½)/w, a = 2, w = 0.08.
// The neck pinches within 24 frames (measured: frame 17 with mlsls, 21 with levelset) and the
// dumbbell splits into `dumbbell` and `dumbbell.1`, half the volume each; the total volume
// through the frame of the split stays within 0.5% of the frame before (measured +0.05%, −0.25%).
TEST_P(TestTopology, ADumbbellPinchedByTheFlowSplitsInTwo) {
  json doc = bubbleScene(
      GetParam(),
      json::array({{{"name", "dumbbell"},
                    {"phase", "air"},
                    {"shape",
                     {{"type", "union"},
                      {"shapes",
                       {circle(0.3, 0.5, 0.12),
                        circle(0.7, 0.5, 0.12),
                        {{"type", "box"}, {"min", {0.3, 0.47}}, {"max", {0.7, 0.53}}}}}}}}}));
  doc["domain"]["resolution"] = 64;
  doc["gravity"] = {0.0, 0.0};
  doc["time"]["frames"] = 24;
  doc["velocity"] = {
      {"prescribed",
       {{"x", "2*0.08*tanh((x-0.5)/0.08)"}, {"y", "-2*(y-0.5)*(1-tanh((x-0.5)/0.08)^2)"}}}};
  TopologyRun run(doc);
  double before = run.volume(1);
  for (int frame = 1; frame <= 24; ++frame) {
    const FrameStats stats = run.frame();
    if (stats.events.empty()) {
      before = run.volume(1);
      continue;
    }
    ASSERT_EQ(stats.events.size(), 1u) << "frame " << frame;
    EXPECT_EQ(stats.events[0].kind, TopologyKind::kSplit);
    EXPECT_EQ(stats.events[0].regions, (std::vector<int>{1, 2}));
    EXPECT_EQ(run.table()[2].name, "dumbbell.1");
    EXPECT_EQ(run.table()[2].parent, 1);
    const double left = run.volume(1), right = run.volume(2);
    std::printf("  %s: split in frame %d, volume %+.3f%% through it, halves %.6f / %.6f\n",
                GetParam().c_str(), frame, 100.0 * ((left + right) / before - 1), left, right);
    EXPECT_GE(frame, 10);  // the neck is three cells wide at the start
    EXPECT_NEAR((left + right) / before, 1.0, 0.005);
    EXPECT_NEAR(left / right, 1.0, 0.01);  // the flow is symmetric about x = 1/2
    EXPECT_NEAR(run.table()[1].rest_volume + run.table()[2].rest_volume, 0.1, 0.002);
    return;
  }
  ADD_FAILURE() << "the neck did not pinch in 24 frames";
}

// One region given as two circles far apart: the first substep makes the smaller one a region
// of its own, named after the first, with its share of the rest volume and its own particles.
TEST_P(TestTopology, APieceOfARegionBecomesARegion) {
  TopologyRun run(bubbleScene(
      GetParam(),
      json::array({{{"name", "pair"},
                    {"phase", "air"},
                    {"shape",
                     {{"type", "union"},
                      {"shapes", {circle(0.3, 0.5, 0.15), circle(0.72, 0.5, 0.1)}}}}}})));
  const double rest = run.table()[1].rest_volume;
  const FrameStats stats = run.frame();
  ASSERT_EQ(stats.events.size(), 1u);
  EXPECT_EQ(stats.events[0].kind, TopologyKind::kSplit);
  EXPECT_EQ(stats.events[0].regions, (std::vector<int>{1, 2}));
  ASSERT_EQ(run.table().size(), 3);
  EXPECT_EQ(run.table()[2].name, "pair.1");
  EXPECT_EQ(run.table()[2].parent, 1);
  EXPECT_NEAR(run.table()[1].rest_volume + run.table()[2].rest_volume, rest, 1e-12 * rest);
  EXPECT_NEAR(run.table()[2].rest_volume / rest, 0.01 / (0.0225 + 0.01), 0.03);
  EXPECT_NEAR(run.volume(2) / run.table()[2].rest_volume, 1.0, 0.01);
  EXPECT_NEAR(run.volume(1) / run.table()[1].rest_volume, 1.0, 0.01);
  // Each keeps its side of the box: centroids at the circles' x.
  const auto rows = regionStatistics(run.state().interfaces, run.state().velocity);
  EXPECT_NEAR(rows[1].centroid[0], 0.3, 0.01);
  EXPECT_NEAR(rows[2].centroid[0], 0.72, 0.01);
  if (GetParam() == "mlsls") {
    for (int id : {1, 2}) {
      const ParticleSet<2>& set = run.state().particles[static_cast<std::size_t>(id)];
      ASSERT_FALSE(set.empty());
      for (const Vec<2>& x : set.position) EXPECT_EQ(x[0] < 0.5, id == 1);
    }
  }
  EXPECT_TRUE(run.frame().events.empty());  // two regions of one piece each: nothing more
}

// A piece of one cell is not resolved: it goes, its volume is in the event, no region is made.
TEST_P(TestTopology, AFragmentUnderTheThresholdIsRemoved) {
  TopologyRun run(bubbleScene(
      GetParam(),
      json::array(
          {{{"name", "b"},
            {"phase", "air"},
            {"shape",
             {{"type", "union"},
              {"shapes",
               {circle(0.4, 0.5, 0.15), circle(0.8 - 1.0 / 64, 0.5 + 1.0 / 64, 0.02)}}}}}})));
  const FrameStats stats = run.frame();
  ASSERT_FALSE(stats.events.empty());
  EXPECT_EQ(stats.events[0].kind, TopologyKind::kRemove);
  EXPECT_GT(stats.events[0].volumes[0], 0.0);
  EXPECT_LT(stats.events[0].volumes[0], 2.0 / (32 * 32));
  EXPECT_EQ(run.table().size(), 2);
  const auto rows = regionStatistics(run.state().interfaces, run.state().velocity);
  EXPECT_NEAR(rows[1].centroid[0], 0.4, 0.01);
}

// Two bubbles side by side merge at frame 2 (/events/0): one region with both volumes, the
// other keeps its row, merged into the first; it leaves the frame's regions.
TEST_P(TestTopology, AScriptedMergeJoinsTwoBubbles) {
  json doc = bubbleScene(
      GetParam(),
      json::array({{{"name", "left"}, {"phase", "air"}, {"shape", circle(0.37, 0.5, 0.12)}},
                   {{"name", "right"}, {"phase", "air"}, {"shape", circle(0.63, 0.5, 0.12)}}}));
  doc["events"] = json::parse(R"([{"frame": 2, "merge": ["right", "left"]}])");
  TopologyRun run(doc);
  expectRegion2MergesIntoRegion1AtFrame2(run, "/events/0");
}

// "merge": "smallest" every frame from frame 2: the small bubble merges with the big one it
// touches, keeping the lower id (the mid one touches the big one too); at frame 3 the smallest
// left is the far one, which touches no bubble, so nothing happens.
TEST_P(TestTopology, TheSmallestBubbleMergesWithTheBubbleItTouches) {
  json doc = bubbleScene(
      GetParam(),
      json::array({{{"name", "big"}, {"phase", "air"}, {"shape", circle(0.5, 0.55, 0.14)}},
                   {{"name", "small"}, {"phase", "air"}, {"shape", circle(0.28, 0.55, 0.08)}},
                   {{"name", "mid"}, {"phase", "air"}, {"shape", circle(0.75, 0.55, 0.11)}},
                   {{"name", "far"}, {"phase", "air"}, {"shape", circle(0.5, 0.16, 0.09)}}}));
  doc["time"]["frames"] = 3;
  doc["events"] = json::parse(R"([{"frame": 2, "merge": "smallest", "every": 1}])");
  TopologyRun run(doc);
  expectRegion2MergesIntoRegion1AtFrame2(run, "/events/0: the smallest bubble");
  EXPECT_TRUE(run.table()[3].active());
  EXPECT_TRUE(run.frame().events.empty());
  EXPECT_TRUE(run.table()[3].active());
  EXPECT_TRUE(run.table()[4].active());
}

// A droplet released above its bath falls in and merges. One substep per frame (fps 500), so
// that the liquid volume is compared through the substep of the merge: conserved to 0.5%.
TEST_P(TestTopology, ADropletMeetingItsBathMerges) {
  const json halfspace = {{"type", "halfspace"}, {"point", {0, 0.3}}, {"normal", {0, 1}}};
  json doc = scene2D(GetParam(), "air",
                     {{{"name", "bath"}, {"phase", "water"}, {"shape", halfspace}},
                      {{"name", "drop"}, {"phase", "water"}, {"shape", circle(0.5, 0.45, 0.08)}}});
  doc["time"] = {{"fps", 500}, {"frames", 200}};
  doc["gravity"] = {0.0, -9.81};
  TopologyRun run(doc);
  double before = 0.0;
  int merged_at = 0;
  for (int f = 1; f <= 200 && merged_at == 0; ++f) {
    before = run.volume(1) + run.volume(2);
    const FrameStats stats = run.frame();
    ASSERT_EQ(stats.substeps, 1);
    for (const TopologyEvent& e : stats.events)
      if (e.kind == TopologyKind::kMerge) {
        EXPECT_EQ(e.regions, (std::vector<int>{1, 2}));
        EXPECT_EQ(e.reason, "liquids in contact");
        merged_at = f;
      }
  }
  ASSERT_GT(merged_at, 0) << "the drop never reached the bath";
  EXPECT_FALSE(run.table()[2].active());
  std::printf("%s: the drop merged in frame %d; liquid volume through that substep %+.3f%%\n",
              GetParam().c_str(), merged_at, 100.0 * (run.volume(1) / before - 1.0));
  EXPECT_NEAR(run.volume(1) / before, 1.0, 0.005) << "frame " << merged_at;
}

// A bubble just under the surface of a bath (its cap film under one cell) bursts into the air
// after /method/topology/burst_after: it merges into the ambient, and the gas and the liquid
// are conserved to 0.5% through that frame.
TEST_P(TestTopology, ABubbleUnderTheSurfaceBursts) {
  const json surface = {{"type", "halfspace"}, {"point", {0, 0.5}}, {"normal", {0, 1}}};
  const json bath = {{"type", "difference"}, {"shapes", {surface, circle(0.5, 0.4, 0.08)}}};
  json doc = scene2D(GetParam(), "air",
                     {{{"name", "bath"}, {"phase", "water"}, {"shape", bath}},
                      {{"name", "bubble"}, {"phase", "air"}, {"shape", circle(0.5, 0.4, 0.08)}}});
  doc["time"]["frames"] = 3;
  doc["method"]["topology"] = {{"burst_after", 0.06}};
  TopologyRun run(doc);
  EXPECT_TRUE(run.frame().events.empty());  // 1/24 s under the surface: not yet
  const double gas = run.volume(0) + run.volume(2), liquid = run.volume(1);
  const FrameStats stats = run.frame();
  ASSERT_EQ(stats.events.size(), 1u);
  EXPECT_EQ(stats.events[0].kind, TopologyKind::kMerge);
  EXPECT_EQ(stats.events[0].regions, (std::vector<int>{0, 2}));
  EXPECT_EQ(stats.events[0].reason.rfind("burst at the free surface after ", 0), 0u)
      << stats.events[0].reason;
  EXPECT_GE(stats.events[0].time, 0.06);  // in contact from the start: bursts once 0.06 s passed
  EXPECT_FALSE(run.table()[2].active());
  std::printf("%s: burst in frame 2; gas %+.3f%%, liquid %+.3f%% through the frame\n",
              GetParam().c_str(), 100.0 * (run.volume(0) / gas - 1.0),
              100.0 * (run.volume(1) / liquid - 1.0));
  EXPECT_NEAR(run.volume(0) / gas, 1.0, 0.005);
  EXPECT_NEAR(run.volume(1) / liquid, 1.0, 0.005);
}

// A checkpoint after a split holds the new region: a fresh pipeline resumes from it and the next
// frame is the same, bit for bit.
TEST_P(TestTopology, ACheckpointAfterASplitResumes) {
  const json doc = bubbleScene(
      GetParam(),
      json::array(
          {{{"name", "pair"},
            {"phase", "air"},
            {"shape",
             {{"type", "union"}, {"shapes", {circle(0.3, 0.5, 0.15), circle(0.72, 0.5, 0.1)}}}}}}));
  TopologyRun first(doc);
  first.frame();
  ASSERT_EQ(first.table().size(), 3);
  const std::vector<char> saved = first.pipeline.simulation.saveState();
  TopologyRun second(doc);
  second.pipeline.simulation.loadState(saved);
  ASSERT_EQ(second.table().size(), 3);
  EXPECT_EQ(second.table()[2].name, "pair.1");
  EXPECT_EQ(second.table()[2].rest_volume, first.table()[2].rest_volume);
  first.frame();
  second.frame();
  for (int id = 0; id < 3; ++id) EXPECT_EQ(first.volume(id), second.volume(id)) << id;
}

INSTANTIATE_TEST_SUITE_P(BothTrackers, TestTopology, ::testing::Values("mlsls", "levelset"),
                         [](const auto& tracker) { return tracker.param; });

}  // namespace
}  // namespace bubblesim
