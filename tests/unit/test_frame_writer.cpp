#include <gtest/gtest.h>

#include <dirent.h>
#include <unistd.h>
#include <algorithm>
#include <cmath>

#include <openvdb/openvdb.h>
#include <openvdb/points/PointCount.h>
#include <openvdb/points/PointDataGrid.h>

#include "core/io/atomic_file.h"
#include "core/io/frame_writer.h"
#include "core/io/io_error.h"
#include "core/regions/initial_interfaces.h"
#include "core/scene/scene_parser.h"
#include "tests/unit/scene_fixtures.h"

namespace bubblesim {
namespace {

std::string freshFolder(const std::string& name) {
  const std::string folder =
      ::testing::TempDir() + "bubblesim_" + name + "_" + std::to_string(getpid());
  ensureWritableFolder(folder);
  return folder;
}

std::vector<std::string> listFolder(const std::string& folder) {
  std::vector<std::string> names;
  if (DIR* d = opendir(folder.c_str())) {
    while (dirent* e = readdir(d))
      if (std::string(e->d_name) != "." && std::string(e->d_name) != "..")
        names.push_back(e->d_name);
    closedir(d);
  }
  return names;
}

}  // namespace

TEST(TestFrameWriter, FileNamesArePaddedFromFrameOne) {
  EXPECT_EQ(FrameWriter<3>::fileName("bubbles", 1), "bubbles.0001.vdb");
  EXPECT_EQ(FrameWriter<3>::fileName("x", 12345), "x.12345.vdb");
}

TEST(TestFrameWriter, WritesLevelSetsThatReadBackExactly) {
  nlohmann::json doc = testing::bathScene3D();
  doc["regions"].push_back(nlohmann::json::parse(
      R"({"name": "bubble", "phase": "air", "shape": {"type": "sphere", "center": [0.47, 0.52, 0.55], "radius": 0.3}})"));
  doc["regions"][0]["shape"] = nlohmann::json::parse(R"({"type": "difference", "shapes": [
      {"type": "halfspace", "point": [0, 1, 0], "normal": [0, 1, 0]},
      {"type": "sphere", "center": [0.47, 0.52, 0.55], "radius": 0.3}]})");
  doc["output"] = {{"grids", {{"regions", true}, {"velocity", true}}}};
  const Scene scene = parseScene(doc, "t");
  const Grid<3> grid = sceneGrid<3>(scene);
  const InterfaceState<3> st = buildInitialInterfaces<3>(scene, grid);
  MacField<3> u(grid);
  u.face(0, Index<3>(3, 4, 5)) = 1.0f;

  const std::string folder = freshFolder("writer");
  const FrameWriter<3> writer(folder, scene.output, grid);
  const std::string path = writer.write(st, u, {}, FrameInfo{7, 0.25, "t", scene.hash});
  EXPECT_EQ(path, folder + "/frame.0007.vdb");
  EXPECT_EQ(listFolder(folder), std::vector<std::string>{"frame.0007.vdb"});  // no temp left

  openvdb::initialize();
  openvdb::io::File file(path);
  file.open();
  EXPECT_EQ(file.getMetadata()->metaValue<int>("frame"), 7);
  EXPECT_EQ(file.getMetadata()->metaValue<std::string>("scene_hash"), scene.hash);
  auto bubble = openvdb::gridPtrCast<openvdb::FloatGrid>(file.readGrid("bubble"));
  auto surface = openvdb::gridPtrCast<openvdb::FloatGrid>(file.readGrid("surface"));
  auto vel = openvdb::gridPtrCast<openvdb::Vec3SGrid>(file.readGrid("vel"));
  ASSERT_TRUE(bubble && surface && vel);
  for (const char* name : {"air", "bath"}) EXPECT_TRUE(file.readGrid(name)) << name;
  file.close();

  const double dx = grid.dx();
  EXPECT_EQ(bubble->getGridClass(), openvdb::GRID_LEVEL_SET);
  EXPECT_NEAR(bubble->background(), 3 * dx, 1e-7);
  EXPECT_NEAR(bubble->voxelSize()[0], dx, 1e-12);
  EXPECT_EQ(bubble->transform(), surface->transform());  // one shared transform
  int checked = 0;
  for (auto it = bubble->cbeginValueOn(); it; ++it) {
    const openvdb::Vec3d x = bubble->indexToWorld(it.getCoord());
    const double exact = (x - openvdb::Vec3d(0.47, 0.52, 0.55)).length() - 0.3;
    ASSERT_NEAR(*it, exact, 1e-3 * dx);
    ++checked;
  }
  EXPECT_GT(checked, 100);
  // Signed flood fill: deep inside the bubble reads -background, far outside +background.
  const openvdb::Coord centre =
      bubble->transform().worldToIndexCellCentered(openvdb::Vec3d(0.47, 0.52, 0.55));
  EXPECT_FLOAT_EQ(bubble->tree().getValue(centre), -bubble->background());
  EXPECT_FLOAT_EQ(bubble->tree().getValue(openvdb::Coord(0, 30, 0)), bubble->background());
  // The surface is the liquid: the bubble is outside it.
  EXPECT_GT(surface->tree().getValue(centre), 0.0f);
  EXPECT_FLOAT_EQ(vel->tree().getValue(openvdb::Coord(3, 4, 5))[0], 0.5f);  // face average
}

TEST(TestFrameWriter, TwoDimensionalScenesFillTheZeroLayer) {
  const Scene scene = parseScene(testing::bubbleScene2D(), "t");
  const Grid<2> grid = sceneGrid<2>(scene);
  const InterfaceState<2> st = buildInitialInterfaces<2>(scene, grid);
  const std::string folder = freshFolder("writer2d");
  const FrameWriter<2> writer(folder, scene.output, grid);
  const std::string path =
      writer.write(st, MacField<2>(grid), {}, FrameInfo{1, 0.1, "t", scene.hash});
  openvdb::initialize();
  openvdb::io::File file(path);
  file.open();
  auto surface = openvdb::gridPtrCast<openvdb::FloatGrid>(file.readGrid("surface"));
  file.close();
  const openvdb::CoordBBox box = surface->evalActiveVoxelBoundingBox();
  EXPECT_EQ(box.min().z(), 0);
  EXPECT_EQ(box.max().z(), 0);
  EXPECT_NEAR(surface->indexToWorld(openvdb::Coord(0, 0, 0)).z(), 0.0, 1e-12);
}

// /output/up_axis "z" (for Blender): the scene's y is world z and its z world -y, in the level
// sets' transform, in vel's values and in the particle file's positions and normals.
TEST(TestFrameWriter, ZUpTurnsTheFramesAQuarterTurnAboutX) {
  nlohmann::json doc = testing::bubbleScene2D();
  doc["method"] = {{"tracker", "mlsls"}};
  doc["output"] = {{"up_axis", "z"}, {"grids", {{"particles", true}, {"velocity", true}}}};
  const Scene scene = parseScene(doc, "t");
  const Grid<2> grid = sceneGrid<2>(scene);
  const InterfaceState<2> st = buildInitialInterfaces<2>(scene, grid);
  MacField<2> velocity(grid);
  for (float& v : velocity.component(1)) v = 2.0f;  // upwards in the scene
  std::vector<ParticleSet<2>> particles(2);
  particles[1].add(Vec<2>(0.5, 0.7), Vec<2>(0.0, 1.0));  // the bubble's top
  const std::string folder = freshFolder("writer_z_up");
  const FrameWriter<2> writer(folder, scene.output, grid);
  const std::string path =
      writer.write(st, velocity, particles, FrameInfo{1, 0.1, "t", scene.hash});
  openvdb::initialize();
  openvdb::io::File frame(path);
  frame.open();
  EXPECT_EQ(frame.getMetadata()->metaValue<std::string>("up_axis"), "z");
  auto surface = openvdb::gridPtrCast<openvdb::FloatGrid>(frame.readGrid("surface"));
  auto vel = openvdb::gridPtrCast<openvdb::Vec3SGrid>(frame.readGrid("vel"));
  frame.close();
  const Vec<2> centre = grid.cellCenter(Index<2>(3, 20));
  const openvdb::Vec3d x = surface->indexToWorld(openvdb::Coord(3, 20, 0));
  EXPECT_NEAR(x.x(), centre[0], 1e-12);
  EXPECT_NEAR(x.y(), 0.0, 1e-12);
  EXPECT_NEAR(x.z(), centre[1], 1e-12);
  const openvdb::Vec3s u = vel->tree().getValue(openvdb::Coord(3, 20, 0));
  EXPECT_NEAR(u.x(), 0.0f, 1e-6f);
  EXPECT_NEAR(u.y(), 0.0f, 1e-6f);
  EXPECT_NEAR(u.z(), 2.0f, 1e-6f);

  openvdb::io::File file(writer.particlesPathFor(1));
  file.open();
  auto points = openvdb::gridPtrCast<openvdb::points::PointDataGrid>(file.readGrid("particles"));
  file.close();
  int seen = 0;
  for (auto leaf = points->tree().cbeginLeaf(); leaf; ++leaf) {
    const openvdb::points::AttributeHandle<openvdb::Vec3f> position(leaf->constAttributeArray("P"));
    const openvdb::points::AttributeHandle<openvdb::Vec3f> normal(leaf->constAttributeArray("N"));
    for (auto index = leaf->beginIndexOn(); index; ++index, ++seen) {
      const openvdb::Vec3d p =
          points->indexToWorld(index.getCoord().asVec3d() + position.get(*index));
      EXPECT_NEAR((p - openvdb::Vec3d(0.5, 0.0, 0.7)).length(), 0.0, 1e-6);
      EXPECT_NEAR((normal.get(*index) - openvdb::Vec3f(0.0f, 0.0f, 1.0f)).length(), 0.0, 1e-6);
    }
  }
  EXPECT_EQ(seen, 1);
}

TEST(TestFrameWriter, UnwritableFolderIsAnIoErrorAndLeavesNothing) {
  const Scene scene = parseScene(testing::bubbleScene2D(), "t");
  const Grid<2> grid = sceneGrid<2>(scene);
  const InterfaceState<2> st = buildInitialInterfaces<2>(scene, grid);
  const FrameWriter<2> writer("/nonexistent_bubblesim_folder", scene.output, grid);
  EXPECT_THROW(writer.write(st, MacField<2>(grid), {}, FrameInfo{1, 0.1, "t", scene.hash}),
               IoError);
}

TEST(TestFrameWriter, ParticlesGoToTheirOwnFileAsAPointGrid) {
  nlohmann::json doc = testing::bubbleScene2D();
  doc["method"] = {{"tracker", "mlsls"}};
  doc["output"] = {{"grids", {{"particles", true}}}};
  const Scene scene = parseScene(doc, "t");
  const Grid<2> grid = sceneGrid<2>(scene);
  const InterfaceState<2> st = buildInitialInterfaces<2>(scene, grid);
  // Region 1 ("bubble"): 200 particles on its circle (centre (0.5, 0.5), R = 0.2), outward
  // normals; region 0 ("water"): 3 particles.
  std::vector<ParticleSet<2>> particles(2);
  const int count = 200;
  for (int n = 0; n < count; ++n) {
    const double angle = 2 * M_PI * n / count;
    const Vec<2> normal(std::cos(angle), std::sin(angle));
    particles[1].add(Vec<2>(0.5, 0.5) + 0.2 * normal, normal);
  }
  for (int n = 0; n < 3; ++n) particles[0].add(Vec<2>(0.1 + 0.2 * n, 0.9), Vec<2>(0.0, -1.0));

  const std::string folder = freshFolder("writer_particles");
  const FrameWriter<2> writer(folder, scene.output, grid);
  const std::string path =
      writer.write(st, MacField<2>(grid), particles, FrameInfo{3, 0.1, "t", scene.hash});
  EXPECT_EQ(writer.particlesPathFor(3), folder + "/frame_particles.0003.vdb");
  std::vector<std::string> files = listFolder(folder);
  std::sort(files.begin(), files.end());
  EXPECT_EQ(files, (std::vector<std::string>{"frame.0003.vdb", "frame_particles.0003.vdb"}));

  openvdb::initialize();
  openvdb::io::File frame(path);  // the level sets' file holds no point grid
  frame.open();
  EXPECT_FALSE(frame.hasGrid("particles"));
  frame.close();
  openvdb::io::File file(writer.particlesPathFor(3));
  file.open();
  EXPECT_EQ(file.getMetadata()->metaValue<int>("frame"), 3);
  auto points = openvdb::gridPtrCast<openvdb::points::PointDataGrid>(file.readGrid("particles"));
  file.close();
  ASSERT_TRUE(points);
  EXPECT_EQ(points->metaValue<std::string>("region_names"), "water,bubble");
  EXPECT_EQ(openvdb::points::pointCount(points->tree()), static_cast<openvdb::Index64>(count + 3));
  int on_circle = 0, in_water = 0;
  for (auto leaf = points->tree().cbeginLeaf(); leaf; ++leaf) {
    const openvdb::points::AttributeHandle<openvdb::Vec3f> position(leaf->constAttributeArray("P"));
    const openvdb::points::AttributeHandle<openvdb::Vec3f> normal(leaf->constAttributeArray("N"));
    const openvdb::points::AttributeHandle<int> region(leaf->constAttributeArray("region"));
    for (auto index = leaf->beginIndexOn(); index; ++index) {
      const openvdb::Vec3d x =
          points->indexToWorld(index.getCoord().asVec3d() + position.get(*index));
      const openvdb::Vec3f n = normal.get(*index);
      EXPECT_NEAR(x.z(), 0.0, 1e-12);
      EXPECT_NEAR(n.length(), 1.0, 1e-6);
      if (region.get(*index) == 1) {
        EXPECT_NEAR((x - openvdb::Vec3d(0.5, 0.5, 0.0)).length(), 0.2, 1e-6);
        EXPECT_NEAR(n.dot(openvdb::Vec3f(x - openvdb::Vec3d(0.5, 0.5, 0.0)) / 0.2f), 1.0, 1e-5);
        ++on_circle;
      } else {
        EXPECT_EQ(region.get(*index), 0);
        EXPECT_NEAR(x.y(), 0.9, 1e-6);
        ++in_water;
      }
    }
  }
  EXPECT_EQ(on_circle, count);
  EXPECT_EQ(in_water, 3);

  // The size estimate counts the particle file: n_seed points per cell a region's interface
  // crosses, here two regions on one circle.
  OutputSpec no_particles = scene.output;
  no_particles.particles = false;
  const FrameSizeEstimate with = estimateFrameSize(st, scene.output, 8, grid);
  const FrameSizeEstimate without = estimateFrameSize(st, no_particles, 8, grid);
  EXPECT_EQ(with.grids, without.grids + 1);
  const double per_region = 8 * 2 * M_PI * 0.2 / grid.dx();  // n_seed × perimeter in cells
  EXPECT_GT(static_cast<double>(with.points), 2 * 0.8 * per_region);
  EXPECT_LT(static_cast<double>(with.points), 2 * 1.6 * per_region);
  EXPECT_GT(with.bytes, without.bytes + 28.0 * static_cast<double>(with.points));
}

// grids.region_ids: χ_G as an Int32Grid "region" in <prefix>_regions.NNNN.vdb, each cell's
// region id (the ambient, 0, is the background), the names in the grid's metadata.
TEST(TestFrameWriter, RegionIdsGoToTheirOwnFileAsAnInt32Grid) {
  nlohmann::json doc = testing::bubbleScene2D();
  doc["output"] = {{"grids", {{"region_ids", true}}}};
  const Scene scene = parseScene(doc, "t");
  const Grid<2> grid = sceneGrid<2>(scene);
  const InterfaceState<2> st = buildInitialInterfaces<2>(scene, grid);
  const std::string folder = freshFolder("writer_region_ids");
  const FrameWriter<2> writer(folder, scene.output, grid);
  const std::string path = writer.write(st, MacField<2>(grid), {}, FrameInfo{4, 0.1, "t", "h"});
  EXPECT_EQ(writer.regionIdsPathFor(4), folder + "/frame_regions.0004.vdb");
  std::vector<std::string> files = listFolder(folder);
  std::sort(files.begin(), files.end());
  EXPECT_EQ(files, (std::vector<std::string>{"frame.0004.vdb", "frame_regions.0004.vdb"}));

  openvdb::initialize();
  openvdb::io::File frame(path);  // the level sets' file holds no Int32Grid
  frame.open();
  EXPECT_FALSE(frame.hasGrid("region"));
  frame.close();
  openvdb::io::File file(writer.regionIdsPathFor(4));
  file.open();
  EXPECT_EQ(file.getMetadata()->metaValue<int>("frame"), 4);
  auto region = openvdb::gridPtrCast<openvdb::Int32Grid>(file.readGrid("region"));
  file.close();
  ASSERT_TRUE(region);
  EXPECT_EQ(region->metaValue<std::string>("region_names"), "water,bubble");
  EXPECT_EQ(region->background(), 0);
  std::size_t bubble_cells = 0;
  for (std::size_t n = 0; n < grid.cellCount(); ++n) {
    const Index<2> c = grid.cellFromLinear(n);
    EXPECT_EQ(region->tree().getValue(openvdb::Coord(c[0], c[1], 0)), st.chi[n]);
    if (st.chi[n] == 1) ++bubble_cells;
  }
  EXPECT_GT(bubble_cells, 0u);
  EXPECT_EQ(region->activeVoxelCount(), bubble_cells);
  const Vec<2> centre = grid.cellCenter(Index<2>(3, 5));
  EXPECT_NEAR(region->indexToWorld(openvdb::Coord(3, 5, 0)).x(), centre[0], 1e-12);
}

TEST(TestFrameWriter, AFailedFrameLeavesNoParticleFile) {
  nlohmann::json doc = testing::bubbleScene2D();
  doc["output"] = {{"grids", {{"particles", true}, {"region_ids", true}}}};  // mlsls
  const Scene scene = parseScene(doc, "t");
  const Grid<2> grid = sceneGrid<2>(scene);
  const InterfaceState<2> st = buildInitialInterfaces<2>(scene, grid);
  std::vector<ParticleSet<2>> particles(2);
  particles[1].add(Vec<2>(0.5, 0.7), Vec<2>(0.0, 1.0));
  const std::string folder = freshFolder("writer_fails");
  const FrameWriter<2> writer(folder, scene.output, grid);
  // A folder where the frame file's temporary goes: its write fails after the particle file's.
  const std::string blocker = temporaryPathFor(writer.pathFor(2));
  ensureWritableFolder(blocker);
  writeFileAtomically(blocker + "/keep", "x");  // not empty: the writer's clean-up cannot rmdir it
  EXPECT_THROW(writer.write(st, MacField<2>(grid), particles, FrameInfo{2, 0.1, "t", scene.hash}),
               IoError);
  std::vector<std::string> files = listFolder(folder);
  EXPECT_EQ(files, std::vector<std::string>{blocker.substr(blocker.find_last_of('/') + 1)});
}

TEST(TestAtomicFile, FolderBelowAFileIsAnOutputError) {
  const std::string folder = freshFolder("atomic");
  writeFileAtomically(folder + "/plain", "x");
  EXPECT_THROW(ensureWritableFolder(folder + "/plain/sub"), OutputError);
  EXPECT_EQ(listFolder(folder), std::vector<std::string>{"plain"});
}

}  // namespace bubblesim
