#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "core/scene/scene_error.h"
#include "core/scene/scene_parser.h"
#include "core/scene/scene_source.h"
#include "tests/unit/scene_fixtures.h"

namespace bubblesim {

using json = nlohmann::json;

TEST(TestSceneSource, DefaultSceneIsTheCheckedInFileAndParses) {
  std::ifstream in(std::string(BUBBLESIM_SOURCE_DIR) + "/configs/default.json");
  ASSERT_TRUE(in);
  const json on_disk = json::parse(in);
  EXPECT_EQ(defaultSceneDocument(), on_disk);
  const Scene s = parseScene(defaultSceneDocument(), "default");
  EXPECT_GE(s.regionCount(), 2);
}

TEST(TestSceneSource, SyntaxErrorsGiveLineAndColumn) {
  const std::string path = ::testing::TempDir() + "bad_syntax.json";
  {
    std::ofstream out(path);
    out << "{\n  \"dimension\": 2,\n  \"domain\": {,\n}\n";
  }
  try {
    readSceneFile(path);
    FAIL() << "expected a SceneError";
  } catch (const SceneError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.where(), path);
    EXPECT_NE(what.find("line 3, column 14"), std::string::npos) << what;
  }
  std::remove(path.c_str());
}

TEST(TestSceneSource, DuplicateKeysAndHugeNumbersNameTheirPlace) {
  const std::string path = ::testing::TempDir() + "duplicate.json";
  auto whereOf = [&](const std::string& text) {
    std::ofstream(path) << text;
    try {
      readSceneFile(path);
    } catch (const SceneError& e) {
      return e.where();
    }
    return std::string();
  };
  EXPECT_EQ(whereOf(R"({"dimension": 2, "dimension": 3})"), path + ": /dimension");
  EXPECT_EQ(whereOf(R"({"regions": [{"name": "a"}, {"name": "b", "name": "c"}]})"),
            path + ": /regions/1/name");
  EXPECT_EQ(whereOf(R"({"a": [1, [2, 3], {"x": 1}], "b": {"x": 1, "y": {"x": 2}}})"), "");
  EXPECT_EQ(whereOf(R"({"time": {"fps": 1e999}})"), path + ": /time/fps");
  std::remove(path.c_str());
}

TEST(TestSceneSource, MissingFileIsAnInputError) {
  EXPECT_THROW(readSceneFile("/nonexistent/scene.json"), InputError);
  EXPECT_THROW(readSceneFile("/tmp"), InputError);
}

TEST(TestSceneSource, OverridesSetValuesByJsonPointer) {
  json doc = testing::bubbleScene2D();
  applyOverride(doc, "/time/frames=7");  // creates /time/frames
  applyOverride(doc, "/regions/0/shape/radius=0.25");
  applyOverride(doc, "/method={\"tracker\": \"levelset\"}");
  applyOverride(doc, "/ambient/name=sea");             // a bare word is a string
  applyOverride(doc, "/regions/1={\"name\": \"b\"}");  // appends at the end
  EXPECT_EQ(doc["time"]["frames"], 7);
  EXPECT_EQ(doc["regions"][0]["shape"]["radius"], 0.25);
  EXPECT_EQ(doc["method"]["tracker"], "levelset");
  EXPECT_EQ(doc["ambient"]["name"], "sea");
  EXPECT_EQ(doc["regions"][1]["name"], "b");
}

TEST(TestSceneSource, OverridesOfMisspelledKeysAreCaughtByTheParser) {
  json doc = testing::bubbleScene2D();
  applyOverride(doc, "/tme/frames=3");
  try {
    parseScene(doc, "t");
    FAIL() << "expected a SceneError";
  } catch (const SceneError& e) {
    EXPECT_EQ(e.where(), "/tme");
    EXPECT_NE(std::string(e.what()).find("did you mean \"time\""), std::string::npos);
  }
}

TEST(TestSceneSource, BadOverridesNameThePointer) {
  json doc = testing::bubbleScene2D();
  auto where = [&](const std::string& assignment) {
    try {
      applyOverride(doc, assignment);
    } catch (const SceneError& e) {
      return e.where();
    }
    return std::string();
  };
  EXPECT_EQ(where("/regions/5/name=x"), "/regions/5/name");
  EXPECT_EQ(where("/regions/9=1"), "/regions/9");
  EXPECT_EQ(where("/regions/x/name=1"), "/regions/x/name");
  EXPECT_EQ(where("frames=3"), "--set frames=3");
  EXPECT_EQ(where("/dimension/x=1"), "/dimension/x");
}

TEST(TestSceneSource, SceneNamesComeFromFileStems) {
  EXPECT_EQ(sceneNameFromPath("configs/validation/static bubble.json"), "static_bubble");
  EXPECT_EQ(sceneNameFromPath("rise.json"), "rise");
}

}  // namespace bubblesim

namespace bubblesim {

// Regression (tools/fuzz.sh, docs/reliability.md): 20000 nested unions overflowed the stack in
// the recursive shape parser, a crash instead of exit 65. Nesting is now bounded while parsing.
TEST(TestSceneSource, DeepNestingIsASceneErrorNotACrash) {
  std::string shape = R"({"type": "circle", "center": [0.5, 0.5], "radius": 0.2})";
  for (int i = 0; i < 20000; ++i) shape = R"({"type": "union", "shapes": [)" + shape + "]}";
  json base = testing::bubbleScene2D();
  std::string text = base.dump();
  const std::string old_shape = base["regions"][0]["shape"].dump();
  text.replace(text.find(old_shape), old_shape.size(), shape);
  try {
    parseScene(parseSceneText(text, "deep.json"), "deep");
    FAIL() << "expected a SceneError";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("nested deeper than"), std::string::npos) << e.what();
    EXPECT_EQ(e.where().rfind("deep.json: /regions/0/shape/shapes/0/", 0), 0u) << e.where();
  }
  // The same through --set, and through a --set pointer that would create the nesting.
  json document = testing::bubbleScene2D();
  EXPECT_THROW(applyOverride(document, "/regions/0/shape=" + shape), SceneError);
  std::string pointer;
  for (int i = 0; i < 20000; ++i) pointer += "/a";
  EXPECT_THROW(applyOverride(document, pointer + "=1"), SceneError);
  // Shapes nested a few dozen levels deep still parse.
  shape = R"({"type": "circle", "center": [0.5, 0.5], "radius": 0.2})";
  for (int i = 0; i < 40; ++i) shape = R"({"type": "union", "shapes": [)" + shape + "]}";
  text = base.dump();
  text.replace(text.find(old_shape), old_shape.size(), shape);
  EXPECT_EQ(parseScene(parseSceneText(text, "ok.json"), "ok").regions[0].shape.kind,
            Shape::Kind::kUnion);
}

}  // namespace bubblesim
