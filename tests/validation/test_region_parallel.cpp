// The trackers' per-region loop (cpu/tracking/region_parallel.h): small regions run side by
// side, one per task. Every region is visited once, and a foam of small bubbles comes out the
// same bit for bit on one thread and on several, with both trackers.
#include <gtest/gtest.h>
#include <omp.h>

#include <atomic>
#include <string>
#include <vector>

#include "cpu/tracking/region_parallel.h"
#include "tests/validation/pipeline_run.h"

namespace bubblesim {
namespace {

using json = nlohmann::json;

TEST(TestRegionParallel, EveryRegionIsVisitedOnce) {
  // Small regions, one over kSmallRegionWork and one region alone.
  for (const std::vector<std::size_t>& sizes :
       {std::vector<std::size_t>{5, 0, cpu::kSmallRegionWork + 1, 7, 100000, 3},
        std::vector<std::size_t>{1}, std::vector<std::size_t>{}}) {
    std::vector<std::atomic<int>> visits(sizes.size());
    cpu::forEachRegion(
        sizes.size(), [&](std::size_t id) { return sizes[id]; },
        [&](std::size_t id) { ++visits[id]; });
    for (std::size_t id = 0; id < sizes.size(); ++id) EXPECT_EQ(visits[id].load(), 1) << id;
  }
}

// Twelve gas bubbles of 2.5-4 cells rising in water, 64², two frames.
json foamScene(const std::string& tracker) {
  json regions = json::array();
  for (int k = 0; k < 12; ++k)
    regions.push_back({{"name", "b" + std::to_string(k)},
                       {"phase", "air"},
                       {"shape",
                        {{"type", "circle"},
                         {"center", {0.15 + 0.23 * (k % 4), 0.2 + 0.25 * (k / 4)}},
                         {"radius", 0.04 + 0.005 * (k % 5)}}}});
  return {{"dimension", 2},
          {"domain", {{"size", {1.0, 1.0}}, {"resolution", 64}}},
          {"time", {{"fps", 24}, {"frames", 2}}},
          {"gravity", {0.0, -1.0}},
          {"surface_tension", 0.01},
          {"phases",
           {{"water", {{"kind", "liquid"}, {"density", 1000}, {"viscosity", 0.01}}},
            {"air", {{"kind", "gas"}, {"density", 100}, {"viscosity", 0.001}}}}},
          {"ambient", {{"name", "pool"}, {"phase", "water"}}},
          {"regions", regions},
          {"method", {{"tracker", tracker}}}};
}

class TestRegionParallelRuns : public ::testing::TestWithParam<std::string> {};

TEST_P(TestRegionParallelRuns, AFoamComesOutTheSameOnOneThreadAndOnSeveral) {
  auto runWith = [&](int threads) {
    const int saved = omp_get_max_threads();
    omp_set_num_threads(threads);
    testing::PipelineRun2D run(foamScene(GetParam()));
    run.frame();
    run.frame();
    std::vector<double> values;  // every region's φ, then every particle's position
    for (const RegionalLevelSet<2>& phi : run.state().interfaces.phi)
      values.insert(values.end(), phi.data(), phi.data() + phi.storedCells());
    for (const ParticleSet<2>& set : run.state().particles)
      for (const Vec<2>& x : set.position) values.insert(values.end(), {x[0], x[1]});
    omp_set_num_threads(saved);
    return values;
  };
  const std::vector<double> one = runWith(1);
  ASSERT_GT(one.size(), 1000u);
  EXPECT_EQ(one, runWith(2));
  EXPECT_EQ(one, runWith(3));
}

INSTANTIATE_TEST_SUITE_P(BothTrackers, TestRegionParallelRuns,
                         ::testing::Values("mlsls", "levelset"),
                         [](const auto& tracker) { return tracker.param; });

}  // namespace
}  // namespace bubblesim
