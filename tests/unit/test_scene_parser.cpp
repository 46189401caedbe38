#include <gtest/gtest.h>

#include "core/scene/scene_error.h"
#include "core/scene/scene_parser.h"
#include "core/sim/stage_plan.h"
#include "tests/unit/scene_fixtures.h"

namespace bubblesim {
namespace {

using json = nlohmann::json;
using testing::bubbleScene2D;
using testing::errorPointer;

std::string errorText(const json& doc) {
  try {
    parseScene(doc, "t");
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(TestSceneParser, ResolvesDefaults) {
  const Scene s = parseScene(bubbleScene2D(), "bubble");
  EXPECT_EQ(s.name, "bubble");
  EXPECT_EQ(s.dimension, 2);
  EXPECT_EQ(s.domain.resolution[0], 32);
  EXPECT_EQ(s.domain.resolution[1], 32);
  EXPECT_DOUBLE_EQ(s.domain.dx, 1.0 / 32);
  EXPECT_EQ(s.time.fps, 24.0);
  EXPECT_EQ(s.method.tracker, TrackerKind::kMlsls);
  EXPECT_EQ(s.method.advection, AdvectionScheme::kMacCormack);
  EXPECT_EQ(s.boundary[0][0], BoundaryKind::kWallNoSlip);
  EXPECT_DOUBLE_EQ(s.gravity[1], -9.81);
  // The resolved document holds every default and the expanded resolution.
  EXPECT_EQ(s.resolved.at("/method/tracker"_json_pointer), "mlsls");
  EXPECT_EQ(s.resolved.at("/domain/resolution"_json_pointer), json({32, 32}));
  EXPECT_EQ(s.resolved.at("/output/grids/surface"_json_pointer), true);
  EXPECT_EQ(s.resolved.at("/boundary/y+"_json_pointer), "wall_no_slip");
  // A resolved scene parses to the same scene.
  EXPECT_EQ(parseScene(s.resolved, "bubble").hash, s.hash);
}

TEST(TestSceneParser, RegionTableOrderPutsAmbientFirst) {
  const Scene s = parseScene(bubbleScene2D(), "t");
  ASSERT_EQ(s.regionCount(), 2);
  EXPECT_EQ(s.region(0).name, "water");
  EXPECT_EQ(s.region(1).name, "bubble");
  EXPECT_EQ(s.phaseOf(1).kind, PhaseKind::kGas);
  EXPECT_EQ(s.region(1).shape.kind, Shape::Kind::kSphere);
}

TEST(TestSceneParser, HashFollowsContentNotKeyOrder) {
  json a = bubbleScene2D();
  const json b = json::parse(a.dump());  // same content
  EXPECT_EQ(parseScene(a, "t").hash, parseScene(b, "t").hash);
  a["surface_tension"] = 0.07;
  EXPECT_NE(parseScene(a, "t").hash, parseScene(b, "t").hash);
}

TEST(TestSceneParser, CellsMustBeCubic) {
  json doc = bubbleScene2D();
  doc["domain"] = {{"size", {1, 1}}, {"resolution", {32, 30}}};
  EXPECT_EQ(errorPointer(doc), "/domain/resolution/1");
  EXPECT_NE(errorText(doc).find("use 32"), std::string::npos) << errorText(doc);
  doc["domain"] = {{"size", {1, 1.01}}, {"resolution", 32}};
  EXPECT_EQ(errorPointer(doc), "/domain/resolution");
}

TEST(TestSceneParser, OutOfRangeValuesNameTheirPointer) {
  auto with = [](const char* pointer, json value) {
    json doc = bubbleScene2D();
    doc[json::json_pointer(pointer)] = value;
    return errorPointer(doc);
  };
  EXPECT_EQ(with("/dimension", 4), "/dimension");
  EXPECT_EQ(with("/phases/water/density", -1), "/phases/water/density");
  EXPECT_EQ(with("/phases/air/viscosity", -1e-3), "/phases/air/viscosity");
  EXPECT_EQ(with("/time/cfl", 3.0), "/time/cfl");
  EXPECT_EQ(with("/time/frames", 0), "/time/frames");
  EXPECT_EQ(with("/domain/size/0", 0), "/domain/size/0");
  EXPECT_EQ(with("/surface_tension", -1), "/surface_tension");
  EXPECT_EQ(with("/regions/0/shape/radius", 0), "/regions/0/shape/radius");
  EXPECT_EQ(with("/method/narrow_band", 2), "/method/narrow_band");
  EXPECT_EQ(with("/method/pressure", json{{"tolerance", 2}}), "/method/pressure/tolerance");
}

TEST(TestSceneParser, UnknownKeysAnywhereAreRejected) {
  json doc = bubbleScene2D();
  doc["gravty"] = {0, -1};
  EXPECT_EQ(errorPointer(doc), "/gravty");
  EXPECT_NE(errorText(doc).find("did you mean \"gravity\""), std::string::npos);
  doc = bubbleScene2D();
  doc["regions"][0]["shape"]["radus"] = 0.1;
  EXPECT_EQ(errorPointer(doc), "/regions/0/shape/radus");
  doc = bubbleScene2D();
  doc["boundary"] = {{"z-", "open"}};  // 2D has no z sides
  EXPECT_EQ(errorPointer(doc), "/boundary/z-");
}

TEST(TestSceneParser, PhasesAndNamesAreChecked) {
  json doc = bubbleScene2D();
  doc["regions"][0]["phase"] = "aire";
  EXPECT_EQ(errorPointer(doc), "/regions/0/phase");
  EXPECT_NE(errorText(doc).find("did you mean \"air\""), std::string::npos);
  doc = bubbleScene2D();
  doc["regions"][0]["name"] = "water";  // the ambient's name
  EXPECT_EQ(errorPointer(doc), "/regions/0/name");
  doc = bubbleScene2D();
  doc["regions"][0]["name"] = "my bubble";
  EXPECT_EQ(errorPointer(doc), "/regions/0/name");
  doc = bubbleScene2D();
  doc["phases"]["air"]["kind"] = "plasma";
  EXPECT_EQ(errorPointer(doc), "/phases/air/kind");
}

TEST(TestSceneParser, ShapesAreParsedRecursively) {
  json doc = bubbleScene2D();
  doc["regions"][0]["shape"] = json::parse(R"({"type": "difference", "shapes": [
      {"type": "box", "min": [0.1, 0.1], "max": [0.9, 0.9]},
      {"type": "union", "shapes": [{"type": "halfspace", "point": [0, 0.2], "normal": [0, -3]}]}]})");
  const Scene s = parseScene(doc, "t");
  const Shape& shape = s.region(1).shape;
  ASSERT_EQ(shape.kind, Shape::Kind::kDifference);
  ASSERT_EQ(shape.children.size(), 2u);
  const Shape& half = shape.children[1].children[0];
  EXPECT_EQ(half.kind, Shape::Kind::kHalfSpace);
  EXPECT_DOUBLE_EQ(half.normal[1], -1.0);  // normalised
  doc["regions"][0]["shape"]["shapes"][1]["shapes"][0]["normal"] = {0, 0};
  EXPECT_EQ(errorPointer(doc), "/regions/0/shape/shapes/1/shapes/0/normal");
  doc["regions"][0]["shape"] = {{"type", "box"}, {"min", {0.5, 0.5}}, {"max", {0.6, 0.4}}};
  EXPECT_EQ(errorPointer(doc), "/regions/0/shape/max/1");
  doc["regions"][0]["shape"] = {{"type", "difference"}, {"shapes", json::array()}};
  EXPECT_EQ(errorPointer(doc), "/regions/0/shape/shapes");
}

TEST(TestSceneParser, ReservedGridNamesAndMissingTypesAreRejected) {
  json doc = bubbleScene2D();
  doc["regions"][0]["name"] = "surface";
  EXPECT_EQ(errorPointer(doc), "/regions/0/name");
  doc = bubbleScene2D();
  doc["regions"][0]["shape"].erase("type");
  EXPECT_NE(errorText(doc).find("missing required key \"type\""), std::string::npos)
      << errorText(doc);
  doc = bubbleScene2D();
  doc["domain"]["resolution"] = 32.0;  // an integral float is an integer
  EXPECT_EQ(errorPointer(doc), "");
}

TEST(TestSceneParser, EllipsesAndModeShapesAreParsedAndChecked) {
  json doc = bubbleScene2D();
  doc["regions"][0]["shape"] = json::parse(R"({"type": "ellipse", "center": [0.5, 0.5],
      "semi_axes": [0.2, 0.1], "rotation": {"degrees": 90}})");
  Scene s = parseScene(doc, "t");
  const Shape& e = s.region(1).shape;
  ASSERT_EQ(e.kind, Shape::Kind::kEllipsoid);
  EXPECT_DOUBLE_EQ(e.semi_axes[1], 0.1);
  EXPECT_NEAR(e.axes[0][0], 0.0, 1e-15);  // the first axis turned onto +y
  EXPECT_NEAR(e.axes[0][1], 1.0, 1e-15);
  doc["regions"][0]["shape"]["rotation"]["axis"] = {0, 0, 1};
  EXPECT_EQ(errorPointer(doc), "/regions/0/shape/rotation/axis");  // 2D: one rotation axis
  doc["regions"][0]["shape"]["rotation"].erase("axis");
  doc["regions"][0]["shape"]["semi_axes"] = {0.2, 0.0};
  EXPECT_EQ(errorPointer(doc), "/regions/0/shape/semi_axes/1");

  doc["regions"][0]["shape"] = json::parse(R"({"type": "circle", "center": [0.5, 0.5],
      "radius": 0.25, "mode": {"n": 2, "amplitude": 0.05, "axis": [0, 3]}})");
  s = parseScene(doc, "t");
  EXPECT_EQ(s.region(1).shape.mode_n, 2);
  EXPECT_DOUBLE_EQ(s.region(1).shape.mode_amplitude, 0.05);
  EXPECT_DOUBLE_EQ(s.region(1).shape.mode_axis[1], 1.0);  // normalised
  doc["regions"][0]["shape"]["mode"]["amplitude"] = 0.7;
  EXPECT_EQ(errorPointer(doc), "/regions/0/shape/mode/amplitude");
  doc["regions"][0]["shape"]["mode"]["amplitude"] = 0.05;
  doc["regions"][0]["shape"]["mode"]["n"] = 1;
  EXPECT_EQ(errorPointer(doc), "/regions/0/shape/mode/n");
  doc["regions"][0]["shape"]["mode"].erase("n");
  EXPECT_EQ(errorPointer(doc), "/regions/0/shape/mode");

  json doc3 = testing::bathScene3D();
  doc3["regions"].push_back(json::parse(R"({"name": "b", "phase": "air", "shape": {"type":
      "ellipsoid", "center": [0.5, 0.5, 0.5], "semi_axes": [0.1, 0.2, 0.1],
      "rotation": {"degrees": 90, "axis": [1, 0, 0]}}})"));
  const Shape& e3 = parseScene(doc3, "t").regions.back().shape;
  EXPECT_NEAR(e3.axes[1][2], 1.0, 1e-15);  // y turned onto +z about x
  doc3["regions"].back()["shape"]["type"] = "ellipse";
  EXPECT_EQ(errorPointer(doc3), "/regions/1/shape/type");
}

TEST(TestSceneParser, CircleIsTwoDimensional) {
  json doc = testing::bathScene3D();
  doc["regions"].push_back(json::parse(
      R"({"name": "b", "phase": "air", "shape": {"type": "circle", "center": [0.5, 0.5, 0.5], "radius": 0.1}})"));
  EXPECT_EQ(errorPointer(doc), "/regions/1/shape/type");
}

TEST(TestSceneParser, InterfacialFlowTakesItsDefaultsAndNeedsAnInterface) {
  json doc = bubbleScene2D();
  doc["interfacial_flow"] = json::object();
  const Scene scene = parseScene(doc, "t");
  ASSERT_TRUE(scene.interfacial_flow);
  EXPECT_EQ(scene.interfacial_flow->thickness, 1e-6);
  EXPECT_EQ(scene.interfacial_flow->surfactant, 0.0);
  EXPECT_EQ(scene.interfacial_flow->spacing, 0.5);
  EXPECT_EQ(scene.resolved["interfacial_flow"]["spacing"], 0.5);
  EXPECT_TRUE(plansStage(scene, StageId::kInterfacialFlow));
  EXPECT_FALSE(plansStage(parseScene(bubbleScene2D(), "t"), StageId::kInterfacialFlow));
  doc["interfacial_flow"]["thickness"] = -1e-6;
  EXPECT_EQ(errorPointer(doc), "/interfacial_flow/thickness");
  doc["interfacial_flow"] = {{"spacing", 3}};
  EXPECT_EQ(errorPointer(doc), "/interfacial_flow/spacing");
  doc["interfacial_flow"] = {{"rupture", 1e-8}};
  EXPECT_EQ(errorPointer(doc), "/interfacial_flow/rupture");
  doc["interfacial_flow"] = json::object();
  doc["regions"] = json::array();
  EXPECT_EQ(errorPointer(doc), "/interfacial_flow");
  EXPECT_NE(errorText(doc).find("needs an interface"), std::string::npos);
}

// An emitter of air bubbles (dx = 1/32) in bubbleScene2D's water.
json withEmitter(const json& changes) {
  json doc = bubbleScene2D();
  json e = json::parse(R"({"name": "nozzle", "phase": "air",
                           "box": {"min": [0.2, 0.1], "max": [0.8, 0.2]},
                           "rate": 10, "radius": [0.04, 0.05]})");
  e.merge_patch(changes);
  doc["emitters"] = json::array({e});
  return doc;
}

TEST(TestSceneParser, AnEmitterIsParsedWithItsDefaults) {
  const Scene scene = parseScene(withEmitter(json::object()), "t");
  ASSERT_EQ(scene.emitters.size(), 1u);
  const EmitterSpec& e = scene.emitters[0];
  EXPECT_EQ(e.name, "nozzle");
  EXPECT_EQ(scene.phases[static_cast<std::size_t>(e.phase)].name, "air");
  EXPECT_EQ(e.min[1], 0.1);
  EXPECT_EQ(e.max[0], 0.8);
  EXPECT_EQ(e.radius_min, 0.04);
  EXPECT_EQ(e.radius_max, 0.05);
  EXPECT_EQ(e.start, 0.0);
  EXPECT_EQ(e.stop, 2.0);  // 48 frames at 24 fps
  EXPECT_EQ(e.pointer, "/emitters/0");
  EXPECT_EQ(scene.resolved.at("/emitters/0/stop"_json_pointer), 2.0);
  const Scene fixed = parseScene(withEmitter({{"radius", 0.05}}), "t");
  EXPECT_EQ(fixed.emitters[0].radius_min, 0.05);
  EXPECT_EQ(fixed.emitters[0].radius_max, 0.05);
  // Absent, the key stays out of the resolved scene: scenes without emitters hash as before.
  EXPECT_FALSE(parseScene(bubbleScene2D(), "t").resolved.contains("emitters"));
}

TEST(TestSceneParser, AnEmitterThatCannotWorkIsAnErrorAtItsKey) {
  const std::pair<json, std::string> cases[] = {
      {{{"phase", "water"}}, "/emitters/0/phase"},            // not a gas
      {{{"phase", "steam"}}, "/emitters/0/phase"},            // no such phase
      {{{"name", "bubble"}}, "/emitters/0/name"},             // a region's name
      {{{"name", "surface"}}, "/emitters/0/name"},            // a frame file's grid
      {{{"name", "my nozzle"}}, "/emitters/0/name"},          // not portable
      {{{"radius", 0.02}}, "/emitters/0/radius"},             // under one cell
      {{{"radius", {0.05, 0.04}}}, "/emitters/0/radius"},     // not [smallest, largest]
      {{{"radius", {0.05, -0.04}}}, "/emitters/0/radius/1"},  // not > 0
      {{{"radius", 0.6}}, "/emitters/0/radius"},              // wider than the domain
      {{{"rate", 0}}, "/emitters/0/rate"},
      {{{"start", 1}, {"stop", 0.5}}, "/emitters/0/stop"},
      {{{"box", {{"min", {0.5, 0.1}}, {"max", {0.4, 0.2}}}}}, "/emitters/0/box/min/0"},
      {{{"box", {{"min", {0.2, 0.1}}, {"max", {0.8, 1.2}}}}}, "/emitters/0/box/max/1"},
      {{{"box", {{"min", {0.2, 0.1, 0}}, {"max", {0.8, 0.2, 0}}}}}, "/emitters/0/box/min"},
      {{{"size", 1}}, "/emitters/0/size"},
      {{{"start", 3}}, "/emitters/0/start"},  // after the run's end (2 s), with no stop given
      // No centre keeps a bubble 2 cells (+ r) from the floor: it would wait for ever.
      {{{"box", {{"min", {0.2, 0.0}}, {"max", {0.8, 0.05}}}}}, "/emitters/0/box"},
  };
  for (const auto& [changes, pointer] : cases)
    EXPECT_EQ(errorPointer(withEmitter(changes)), pointer) << changes.dump();
  json gas_only = withEmitter(json::object());
  gas_only["ambient"]["phase"] = "air";
  EXPECT_EQ(errorPointer(gas_only), "/emitters/0");
  EXPECT_NE(errorText(gas_only).find("needs a liquid region"), std::string::npos);
}

// An emitter brings interfaces to a scene of the ambient alone: the tracker runs, and the
// emission stage after the topology stage.
TEST(TestSceneParser, AnEmitterIntoAPoolOfWaterPlansTheTrackerAndTheEmission) {
  json doc = withEmitter(json::object());
  doc["regions"] = json::array();
  doc["surface_tension"] = 0.07;
  const Scene scene = parseScene(doc, "t");
  std::vector<std::string> names;
  for (const PlannedStage& s : planStages(scene)) names.push_back(s.name);
  EXPECT_EQ(names, (std::vector<std::string>{
                       "advect_interfaces", "particle_to_grid", "grid_to_particle", "emit_bubbles",
                       "interface_curvature", "advect_velocity", "projection"}));
}

// A jet (dx = 1/16) pouring down through the top of bathScene3D's box, whose top is open.
json withSource(const json& changes) {
  json doc = testing::bathScene3D();
  doc["boundary"] = {{"y+", "open"}};
  json s = json::parse(R"({"name": "jet", "region": "bath", "side": "y+",
                           "centre": [0.5, 0.25], "radius": 0.1, "speed": 2})");
  s.merge_patch(changes);
  doc["sources"] = json::array({s});
  return doc;
}

TEST(TestSceneParser, ASourceIsParsedWithItsDefaults) {
  const Scene scene = parseScene(withSource(json::object()), "t");
  ASSERT_EQ(scene.sources.size(), 1u);
  const SourceSpec& s = scene.sources[0];
  EXPECT_EQ(s.name, "jet");
  EXPECT_EQ(s.region, 1);
  EXPECT_EQ(s.axis, 1);
  EXPECT_EQ(s.side, 1);
  EXPECT_EQ(s.centre[0], 0.5);
  EXPECT_EQ(s.centre[1], 2.0);  // on the top side
  EXPECT_EQ(s.centre[2], 0.25);
  EXPECT_EQ(s.radius, 0.1);
  EXPECT_EQ(s.speed, 2.0);
  EXPECT_EQ(s.start, 0.0);
  EXPECT_EQ(s.stop, 2.0);  // 48 frames at 24 fps
  EXPECT_EQ(scene.resolved.at("/sources/0/stop"_json_pointer), 2.0);
  std::vector<std::string> names;
  for (const PlannedStage& p : planStages(scene)) names.push_back(p.name);
  EXPECT_EQ(names.front(), "liquid_sources");
  // Absent, the key stays out of the resolved scene: scenes without sources hash as before.
  EXPECT_FALSE(parseScene(testing::bathScene3D(), "t").resolved.contains("sources"));
}

TEST(TestSceneParser, ASourceThatCannotWorkIsAnErrorAtItsKey) {
  const std::pair<json, std::string> cases[] = {
      {{{"region", "air"}}, "/sources/0/region"},          // the ambient: no region of /regions
      {{{"region", "sea"}}, "/sources/0/region"},          // no such region
      {{{"name", "my jet"}}, "/sources/0/name"},           // not portable
      {{{"side", "w+"}}, "/sources/0/side"},               // no such side
      {{{"centre", {0.5}}}, "/sources/0/centre"},          // two coordinates on a side of a box
      {{{"centre", {0.95, 0.5}}}, "/sources/0/centre/0"},  // the disk leaves the side
      {{{"centre", {0.5, 0.12}}}, "/sources/0/centre/1"},  // within a cell of the edge
      {{{"radius", 0.05}}, "/sources/0/radius"},           // under one cell
      {{{"speed", 0}}, "/sources/0/speed"},
      {{{"start", 1}, {"stop", 0.5}}, "/sources/0/stop"},
      {{{"start", 3}}, "/sources/0/start"},  // after the run's end (2 s), with no stop given
      {{{"size", 1}}, "/sources/0/size"},
  };
  for (const auto& [changes, pointer] : cases)
    EXPECT_EQ(errorPointer(withSource(changes)), pointer) << changes.dump();
  json twice = withSource(json::object());
  twice["sources"].push_back(twice["sources"][0]);
  EXPECT_EQ(errorPointer(twice), "/sources/1/name");
  json gas = withSource(json::object());
  gas["regions"].push_back(json::parse(R"({"name": "b", "phase": "air",
      "shape": {"type": "sphere", "center": [0.5, 0.5, 0.5], "radius": 0.2}})"));
  gas["sources"][0]["region"] = "b";
  EXPECT_EQ(errorPointer(gas), "/sources/0/region");
  json closed = withSource(json::object());
  closed.erase("boundary");
  EXPECT_EQ(errorPointer(closed), "/sources/0");
  EXPECT_NE(errorText(closed).find("closed box"), std::string::npos);
  json flat = withSource({{"side", "z-"}, {"centre", {0.5}}});
  flat["dimension"] = 2;
  flat["domain"] = {{"size", {1, 2}}, {"resolution", 16}};
  flat["regions"][0]["shape"] = {{"type", "halfspace"}, {"point", {0, 1}}, {"normal", {0, 1}}};
  EXPECT_EQ(errorPointer(flat), "/sources/0/side");
  flat["sources"][0]["side"] = "y+";
  EXPECT_EQ(errorPointer(flat), "");
}

// /events: two region names of the scene, a frame of the run; sorted by frame.
TEST(TestSceneParser, EventsNameRegionsAndFramesOfTheScene) {
  json doc = bubbleScene2D();
  doc["time"] = {{"frames", 5}};
  doc["events"] = json::parse(R"([{"frame": 4, "merge": ["bubble", "water"]},
                                  {"frame": 2, "merge": ["water", "bubble"]}])");
  EXPECT_EQ(errorPointer(doc), "/events/0/merge");  // a gas region and a liquid one
  doc["regions"].push_back(json::parse(R"({"name": "drop", "phase": "water",
      "shape": {"type": "circle", "center": [0.8, 0.8], "radius": 0.05}})"));
  doc["events"] = json::parse(R"([{"frame": 4, "merge": ["drop", "water"]},
                                  {"frame": 2, "merge": ["water", "drop"]}])");
  const Scene scene = parseScene(doc, "t");
  ASSERT_EQ(scene.events.size(), 2u);
  EXPECT_EQ(scene.events[0].frame, 2);
  EXPECT_EQ(scene.events[0].pointer, "/events/1");
  EXPECT_EQ(scene.events[1].merge[0], "drop");
  doc["events"][0]["frame"] = 6;
  EXPECT_EQ(errorPointer(doc), "/events/0/frame");
  doc["events"][0]["frame"] = 0;
  EXPECT_EQ(errorPointer(doc), "/events/0/frame");
  doc["events"][0]["frame"] = 3;
  doc["events"][0]["merge"] = {"drop", "nothing"};
  EXPECT_EQ(errorPointer(doc), "/events/0/merge/1");
  doc["events"][0]["merge"] = {"drop", "drop"};
  EXPECT_EQ(errorPointer(doc), "/events/0/merge");
  doc["events"][0]["merge"] = {"drop"};
  EXPECT_EQ(errorPointer(doc), "/events/0/merge");
  doc["regions"].push_back(json::parse(R"({"name": "other", "phase": "air",
      "shape": {"type": "circle", "center": [0.2, 0.2], "radius": 0.05}})"));
  doc["events"][0]["merge"] = {"bubble", "other"};
  EXPECT_NO_THROW(parseScene(doc, "t"));
  doc["events"][0] = {{"frame", 3}, {"merge", {"bubble", "other"}}, {"burst", true}};
  EXPECT_EQ(errorPointer(doc), "/events/0/burst");
}

// {"merge": "smallest", "every": N}: one event per frame it fires in; it needs two bubbles.
TEST(TestSceneParser, ASmallestMergeRepeatsEveryNFrames) {
  json doc = bubbleScene2D();
  doc["time"] = {{"frames", 9}};
  doc["events"] = json::parse(R"([{"frame": 3, "merge": "smallest", "every": 3}])");
  EXPECT_EQ(errorPointer(doc), "/events/0/merge");  // one bubble only
  EXPECT_NE(errorText(doc).find("at least two gas regions"), std::string::npos);
  doc["regions"].push_back(json::parse(R"({"name": "other", "phase": "air",
      "shape": {"type": "circle", "center": [0.2, 0.2], "radius": 0.05}})"));
  doc["events"].push_back(json::parse(R"({"frame": 4, "merge": ["bubble", "other"]})"));
  const Scene scene = parseScene(doc, "t");
  ASSERT_EQ(scene.events.size(), 4u);  // frames 3, 4 (the named merge), 6, 9
  EXPECT_EQ(scene.events[0].frame, 3);
  EXPECT_TRUE(scene.events[0].smallest);
  EXPECT_EQ(scene.events[0].pointer, "/events/0");
  EXPECT_EQ(scene.events[1].frame, 4);
  EXPECT_FALSE(scene.events[1].smallest);
  EXPECT_EQ(scene.events[2].frame, 6);
  EXPECT_EQ(scene.events[3].frame, 9);
  doc["events"][0].erase("every");
  EXPECT_EQ(parseScene(doc, "t").events.size(), 2u);  // once, at frame 3
  doc["events"][0]["merge"] = "largest";
  EXPECT_EQ(errorPointer(doc), "/events/0/merge");
  doc["events"][0]["merge"] = "smallest";
  doc["events"][0]["every"] = 0;
  EXPECT_EQ(errorPointer(doc), "/events/0/every");
  doc["events"][1]["every"] = 2;
  doc["events"][0]["every"] = 1;
  EXPECT_EQ(errorPointer(doc), "/events/1/every");  // a named merge does not repeat
}

TEST(TestSceneParser, ParticleOutputNeedsTheMlslsTracker) {
  json doc = bubbleScene2D();
  doc["output"] = {{"grids", {{"particles", true}}}};
  doc["method"]["tracker"] = "levelset";
  EXPECT_EQ(errorPointer(doc), "/output/grids/particles");
  EXPECT_NE(errorText(doc).find("levelset tracker has no particles"), std::string::npos);
  doc["method"]["tracker"] = "mlsls";
  EXPECT_TRUE(parseScene(doc, "t").output.particles);
}

TEST(TestSceneParser, SchemaKeyIsAllowedAndDropped) {
  json doc = bubbleScene2D();
  doc["$schema"] = "schema/scene.schema.json";
  const Scene s = parseScene(doc, "t");
  EXPECT_FALSE(s.resolved.contains("$schema"));
}

TEST(TestSceneParser, CommentIsDroppedAndLeavesTheHashAsItWas) {
  json doc = bubbleScene2D();
  const std::string hash = parseScene(doc, "t").hash;
  doc["$comment"] = "what the scene shows";
  EXPECT_EQ(parseScene(doc, "t").hash, hash);
  doc["$comment"] = {"first line", "second line"};
  const Scene s = parseScene(doc, "t");
  EXPECT_FALSE(s.resolved.contains("$comment"));
  EXPECT_EQ(s.hash, hash);
}

TEST(TestSceneParser, CommentThatIsNoTextIsAnError) {
  json doc = bubbleScene2D();
  doc["$comment"] = 3;
  EXPECT_EQ(errorPointer(doc), "/$comment");
  EXPECT_NE(errorText(doc).find("a string or an array of strings"), std::string::npos);
  doc["$comment"] = {"a line", 4};
  EXPECT_EQ(errorPointer(doc), "/$comment/1");
}

// Regression (tools/fuzz.sh, docs/reliability.md): a resolution of 4.97e50 was cast to int
// (undefined behaviour, caught by UBSan); so was the cell count one resolution number implies.
TEST(TestSceneParser, HugeResolutionsAreRangeErrors) {
  json doc = bubbleScene2D();
  doc["domain"]["resolution"] = {4.97778e50, 32};
  EXPECT_EQ(errorPointer(doc), "/domain/resolution/0");
  doc["domain"]["resolution"] = {32, -1e300};
  EXPECT_EQ(errorPointer(doc), "/domain/resolution/1");
  doc["domain"]["resolution"] = 1;
  doc["domain"]["size"] = {1e-9, 1e9};  // the extremes of /domain/size: 1e18 cells along y
  EXPECT_EQ(errorPointer(doc), "/domain/resolution");
  EXPECT_NE(errorText(doc).find("more than 1e9 cells along y"), std::string::npos);
}

TEST(TestSceneParser, QualityPresetFillsOnlyMissingKeys) {
  const Scene plain = parseScene(bubbleScene2D(), "t");
  EXPECT_EQ(plain.quality, "production");
  EXPECT_EQ(plain.resolved.at("quality"), "production");
  json doc = bubbleScene2D();
  doc["quality"] = "production";
  EXPECT_EQ(parseScene(doc, "t").hash, plain.hash);  // the default, spelled out

  doc["quality"] = "preview";
  const Scene preview = parseScene(doc, "t");
  EXPECT_DOUBLE_EQ(preview.method.pressure_tolerance, 1e-4);
  EXPECT_DOUBLE_EQ(preview.time.cfl, 2.0);
  EXPECT_EQ(preview.method.advection, plain.method.advection);  // not in the preset
  EXPECT_EQ(preview.method.particles_per_cell, plain.method.particles_per_cell);

  doc["time"] = {{"cfl", 0.25}};  // a key given by the scene wins over the preset
  const Scene own_cfl = parseScene(doc, "t");
  EXPECT_DOUBLE_EQ(own_cfl.time.cfl, 0.25);
  EXPECT_DOUBLE_EQ(own_cfl.method.pressure_tolerance, 1e-4);
  EXPECT_EQ(own_cfl.resolved.at("time").at("cfl"), 0.25);

  doc["quality"] = "validation";
  doc["method"] = {{"pressure", {{"max_iterations", 900}}}};  // a sibling key stays
  const Scene validation = parseScene(doc, "t");
  EXPECT_DOUBLE_EQ(validation.method.pressure_tolerance, 1e-8);
  EXPECT_EQ(validation.method.pressure_max_iterations, 900);
  EXPECT_DOUBLE_EQ(validation.time.cfl, 0.25);
}

TEST(TestSceneParser, QualityPresetErrorsNameTheirPointer) {
  json doc = bubbleScene2D();
  doc["quality"] = "previw";
  EXPECT_EQ(errorPointer(doc), "/quality");
  EXPECT_NE(errorText(doc).find("did you mean \"preview\""), std::string::npos);
  doc["quality"] = 3;
  EXPECT_EQ(errorPointer(doc), "/quality");
  doc["quality"] = "preview";
  doc["method"] = "fast";  // not an object: the preset leaves it, the parser names it
  EXPECT_EQ(errorPointer(doc), "/method");
}

}  // namespace bubblesim
