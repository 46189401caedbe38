#include <gtest/gtest.h>

#include <set>

#include "core/scene/scene_error.h"
#include "core/scene/scene_parser.h"
#include "core/scene/sweep.h"
#include "core/sim/memory_estimate.h"
#include "core/sim/seeded_draw.h"
#include "tests/unit/scene_fixtures.h"

namespace bubblesim {

using json = nlohmann::json;

TEST(TestSweep, ValuesSplitAtTopLevelCommasOnly) {
  const Variation a = parseVariation("/time/frames=1,2,3");
  EXPECT_EQ(a.pointer, "/time/frames");
  EXPECT_EQ(a.values, (std::vector<json>{1, 2, 3}));
  const Variation b = parseVariation("/domain/resolution=[64,128],[128,256]");
  EXPECT_EQ(b.values, (std::vector<json>{json{64, 128}, json{128, 256}}));
  EXPECT_EQ(b.texts, (std::vector<std::string>{"[64,128]", "[128,256]"}));
  const Variation c = parseVariation(R"(/name="a,b",c,{"k":[1,2]})");
  EXPECT_EQ(c.values, (std::vector<json>{"a,b", "c", json{{"k", {1, 2}}}}));
  const Variation d = parseVariation(R"(/name="say \"x,y\"",z)");
  EXPECT_EQ(d.values, (std::vector<json>{"say \"x,y\"", "z"}));
  EXPECT_EQ(parseVariation("/seed=7").values, (std::vector<json>{7}));
}

TEST(TestSweep, MalformedVariationsAreSceneErrors) {
  for (const char* bad : {"time/frames=1,2", "/time/frames", "/time/frames=", "/a=1,,2", "/a=1,",
                          "/a=[1,2", "/a=1]", "/a=\"open", "/a={\"k\":1"}) {
    SCOPED_TRACE(bad);
    EXPECT_THROW(parseVariation(bad), SceneError);
  }
  try {
    parseVariation("/a=1,,2");
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_EQ(e.where(), "--vary /a=1,,2");
  }
}

TEST(TestSweep, CartesianProductInRowMajorOrder) {
  const Sweep sweep({parseVariation("/a=1,2"), parseVariation("/b=x,y,z")});
  ASSERT_EQ(sweep.size(), 6u);
  EXPECT_EQ(sweep.choices(0), (std::vector<std::size_t>{0, 0}));
  EXPECT_EQ(sweep.choices(1), (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(sweep.choices(2), (std::vector<std::size_t>{0, 2}));
  EXPECT_EQ(sweep.choices(3), (std::vector<std::size_t>{1, 0}));
  EXPECT_EQ(sweep.choices(5), (std::vector<std::size_t>{1, 2}));
  EXPECT_EQ(sweep.describe(4), "/a=2 /b=y");
}

TEST(TestSweep, RejectsRepeatedPointersAndHugeProducts) {
  EXPECT_THROW(Sweep({parseVariation("/a=1,2"), parseVariation("/a=3")}), SceneError);
  std::vector<Variation> many;
  for (int k = 0; k < 7; ++k)
    many.push_back(parseVariation("/v" + std::to_string(k) + "=0,1,2,3,4,5,6,7,8,9"));
  EXPECT_THROW(Sweep(std::move(many)), SceneError);
}

TEST(TestSweep, VariantDocumentsCarryTheirValuesAndDerivedSeeds) {
  const json base = testing::bubbleScene2D();
  const Sweep sweep(
      {parseVariation("/time/frames=2,3"), parseVariation("/surface_tension=0,0.07")});
  std::set<std::uint64_t> seeds;
  for (std::size_t i = 0; i < sweep.size(); ++i) {
    const Scene s = parseScene(sweep.variantDocument(base, 1, i), "v");
    EXPECT_EQ(s.time.frames, i < 2 ? 2 : 3);
    EXPECT_EQ(s.surface_tension, i % 2 ? 0.07 : 0.0);
    EXPECT_EQ(s.seed, variantSeed(1, i));
    EXPECT_EQ(s.resolved["seed"], variantSeed(1, i));
    seeds.insert(s.seed);
    // Reproducible: the same variant twice is the same scene.
    EXPECT_EQ(parseScene(sweep.variantDocument(base, 1, i), "v").hash, s.hash);
  }
  EXPECT_EQ(seeds.size(), sweep.size());
  // A varied /seed is used as given.
  const Sweep seeded({parseVariation("/seed=5,9")});
  EXPECT_EQ(parseScene(seeded.variantDocument(base, 1, 1), "v").seed, 9u);
  // A pointer that cannot be set names itself.
  const Sweep bad({parseVariation("/regions/4/name=x")});
  try {
    bad.variantDocument(base, 1, 0);
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_EQ(e.where(), "/regions/4/name");
  }
}

TEST(TestSweep, SeedFormulaIsFixedAndFitsTheSceneSeedRange) {
  // The documented formula (docs/batch.md): splitmix64(seed * 2^32 + index) >> 34.
  EXPECT_EQ(variantSeed(1, 0), splitMix64(std::uint64_t{1} << 32) >> 34);
  EXPECT_EQ(splitMix64(0), 0xE220A8397B1DCDAFull);  // the reference splitmix64 output
  std::set<std::uint64_t> seen;
  for (std::uint64_t seed : {0ull, 1ull, 42ull, 2000000000ull})
    for (std::size_t i = 0; i < 1000; ++i) {
      const std::uint64_t s = variantSeed(seed, i);
      EXPECT_LT(s, std::uint64_t{1} << 30);
      seen.insert(s);
    }
  EXPECT_GT(seen.size(), 3990u);  // 30-bit values: collisions are rare, not impossible
}

TEST(TestMemoryEstimate, ParsesByteSizes) {
  EXPECT_EQ(parseByteSize("100"), 100.0);
  EXPECT_EQ(parseByteSize("8G"), 8.0 * 1024 * 1024 * 1024);
  EXPECT_EQ(parseByteSize("8g"), 8.0 * 1024 * 1024 * 1024);
  EXPECT_EQ(parseByteSize("8GiB"), 8.0 * 1024 * 1024 * 1024);
  EXPECT_EQ(parseByteSize("8GB"), 8.0 * 1024 * 1024 * 1024);
  EXPECT_EQ(parseByteSize("512M"), 512.0 * 1024 * 1024);
  EXPECT_EQ(parseByteSize("1.5K"), 1536.0);
  EXPECT_EQ(parseByteSize("2T"), 2.0 * 1024 * 1024 * 1024 * 1024);
  EXPECT_EQ(parseByteSize("64B"), 64.0);
  for (const char* bad : {"", "G", "-1G", "8X", "8 G", " 8G", "8Gi", "inf", "nan", "8GBB"})
    EXPECT_LT(parseByteSize(bad), 0) << bad;
}

}  // namespace bubblesim
