// The interfacial flow's film particles (/interfacial_flow, cpu/film/interfacial_flow.h,
// docs/method.md §6) on small scenes of the real pipeline: they are seeded on the interface at
// the scene's spacing with the film's volume and surfactant, stay on it while a prescribed
// rotation carries them, keep every particle's volume and surfactant, go to the frame's
// _film file (read back with OpenVDB), and resume from a checkpoint bit for bit.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <string>

#include <openvdb/openvdb.h>
#include <openvdb/points/PointCount.h>
#include <openvdb/points/PointDataGrid.h>

#include "apps/pipeline/stage_factory.h"
#include "core/grid/math_constants.h"
#include "core/io/frame_writer.h"
#include "core/scene/scene_parser.h"
#include "cpu/film/interface_projection.h"

namespace bubblesim {
namespace {

using json = nlohmann::json;

constexpr double kRadius = 0.25, kThickness = 5e-7, kSurfactant = 2e-6;

// A gas bubble of radius 0.25 at the centre of a unit box (32^D cells) turned about it (z in
// 3D) at 1 rad/s by a prescribed velocity, its film 0.5 µm thick.
json rotatingBubble(int dimension, const std::string& tracker) {
  const bool three = dimension == 3;
  json doc = {{"dimension", dimension},
              {"domain", {{"size", three ? json{1, 1, 1} : json{1, 1}}, {"resolution", 32}}},
              {"time", {{"fps", 4}, {"frames", 4}, {"cfl", 1}}},
              {"gravity", three ? json{0, 0, 0} : json{0, 0}},
              {"phases",
               {{"water", {{"kind", "liquid"}, {"density", 1000}}},
                {"air", {{"kind", "gas"}, {"density", 1}}}}},
              {"ambient", {{"name", "water"}, {"phase", "water"}}},
              {"regions",
               {{{"name", "bubble"},
                 {"phase", "air"},
                 {"shape",
                  {{"type", three ? "sphere" : "circle"},
                   {"center", three ? json{0.5, 0.5, 0.5} : json{0.5, 0.5}},
                   {"radius", kRadius}}}}}},
              {"velocity", {{"prescribed", {{"x", "-(y-0.5)"}, {"y", "x-0.5"}}}}},
              {"interfacial_flow", {{"thickness", kThickness}, {"surfactant", kSurfactant}}},
              {"method", {{"tracker", tracker}}}};
  if (three) doc["velocity"]["prescribed"]["z"] = "0";
  return doc;
}

template <int D>
struct FilmRun {
  explicit FilmRun(const json& doc) : scene(parseScene(doc, "t")), pipeline(scene, Device::kCpu) {}
  const FilmParticles<D>& film() const { return pipeline.simulation.state().film; }
  Scene scene;
  Pipeline<D> pipeline;
};

// The largest distance of a film particle from the circle or sphere, in cells.
template <int D>
double largestOffset(const FilmParticles<D>& film) {
  double worst = 0.0;
  for (const Vec<D>& x : film.position)
    worst = std::max(worst, std::abs((x - Vec<D>::Constant(0.5)).norm() - kRadius) * 32);
  return worst;
}

template <int D>
double sum(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return s;
}

class TestFilmParticles : public ::testing::TestWithParam<std::string> {};

// Seeded at half a cell: 1/s² particles per unit of area (3D) to the sampling's noise (~3200
// points: 3%); each on the sphere to 0.05 cells (the initial level set's zero lies that close to
// it); every one at η₀ and Γ₀ (V = η₀A, c = Γ₀A with its own area A). The areas sum to the
// sphere's within 4%: the number-density estimate misses 2.6% on the evened-out film
// (docs/validation.md "Film particles"), so the film's volume does too.
TEST_P(TestFilmParticles, SeededOnTheSphereWithTheFilmsVolume) {
  FilmRun<3> run(rotatingBubble(3, GetParam()));
  const FilmParticles<3>& film = run.film();
  const double area = 4.0 * kPi * kRadius * kRadius, s = 0.5 / 32;
  EXPECT_NEAR(film.size() / (area / (s * s)), 1.0, 0.03);
  EXPECT_NEAR(sum<3>(film.area) / area, 1.0, 0.04);
  EXPECT_NEAR(sum<3>(film.volume) / (kThickness * sum<3>(film.area)), 1.0, 1e-12);
  EXPECT_NEAR(sum<3>(film.surfactant) / (kSurfactant * sum<3>(film.area)), 1.0, 1e-12);
  EXPECT_LT(largestOffset(film), 0.05);
  for (std::size_t p = 0; p < film.size(); ++p) {
    EXPECT_NEAR(film.thickness[p] / kThickness, 1.0, 1e-12);
    EXPECT_NEAR(film.concentration[p] / kSurfactant, 1.0, 1e-12);
    EXPECT_EQ(film.id[p], static_cast<long>(p));
  }
}

// Evening out the seeded points brings the spread of their areas (standard deviation over mean)
// from 20% (the projected lattice) to 3.5%; the test asks for under 5%.
TEST(TestFilmParticles3D, TheSeededFilmIsEvenedOut) {
  FilmRun<3> run(rotatingBubble(3, "levelset"));
  const std::vector<double>& a = run.film().area;
  const double mean = sum<3>(a) / a.size();
  double var = 0.0;
  for (double x : a) var += (x - mean) * (x - mean);
  EXPECT_LT(std::sqrt(var / a.size()) / mean, 0.05);
}

// Four frames of the rotation (a full turn is 6.3 s: a sixth of one): no particle is lost, each
// keeps its volume and surfactant, all stay on the sphere, and each has turned by the angle.
TEST_P(TestFilmParticles, CarriedByTheFlowTheyStayOnTheInterface) {
  FilmRun<3> run(rotatingBubble(3, GetParam()));
  const FilmParticles<3> start = run.film();
  FrameStats stats;
  for (int f = 0; f < 4; ++f) stats = run.pipeline.simulation.advanceFrame();
  const FilmParticles<3>& film = run.film();
  ASSERT_EQ(film.size(), start.size());
  EXPECT_EQ(film.volume, start.volume);
  EXPECT_EQ(film.surfactant, start.surfactant);
  EXPECT_EQ(stats.diagnostics.at("interfacial_flow.lost_volume"), 0.0);
  EXPECT_EQ(stats.diagnostics.at("interfacial_flow.volume"), sum<3>(start.volume));
  // On the tracked interface (the projection's 0.01 cells), which itself has moved off the
  // sphere by the tracker's error (levelset: 0.063 cells here).
  double off_interface = 0.0;
  for (const Vec<3>& x : film.position)
    off_interface = std::max(
        off_interface, std::abs(cpu::closestInterface(run.pipeline.simulation.state().interfaces,
                                                      run.pipeline.simulation.state().grid, x)
                                    .psi) *
                           32);
  EXPECT_LT(off_interface, 0.01);
  EXPECT_LT(largestOffset(film), 0.1);
  // Turned by 1 rad about z (t = 1 s): within a tenth of a cell.
  double worst = 0.0;
  for (std::size_t p = 0; p < film.size(); ++p) {
    const Vec<3> r = start.position[p] - Vec<3>::Constant(0.5);
    const Vec<3> turned(std::cos(1.0) * r[0] - std::sin(1.0) * r[1],
                        std::sin(1.0) * r[0] + std::cos(1.0) * r[1], r[2]);
    worst = std::max(worst, (film.position[p] - Vec<3>::Constant(0.5) - turned).norm() * 32);
  }
  EXPECT_LT(worst, 0.1);
}

INSTANTIATE_TEST_SUITE_P(BothTrackers, TestFilmParticles, ::testing::Values("mlsls", "levelset"),
                         [](const auto& tracker) { return tracker.param; });

// In 2D the seeding's count of ~100 points is as noisy as a jittered lattice's intersection with
// a slab: about ±√N (here +7%), hence the 10%. The evened-out points' lengths sum to the
// circle's within 2%.
TEST(TestFilmParticles2D, ACircleHasItsFilmToo) {
  FilmRun<2> run(rotatingBubble(2, "mlsls"));
  const double length = 2.0 * kPi * kRadius, s = 0.5 / 32;
  EXPECT_NEAR(run.film().size() / (length / s), 1.0, 0.1);
  EXPECT_NEAR(sum<2>(run.film().area) / length, 1.0, 0.02);
  run.pipeline.simulation.advanceFrame();
  EXPECT_LT(largestOffset(run.film()), 0.05);
}

// The frame's _film file holds every particle with its attributes (read back with OpenVDB).
TEST(TestFilmParticles3D, TheFrameWritesTheFilmFile) {
  FilmRun<3> run(rotatingBubble(3, "levelset"));
  run.pipeline.simulation.advanceFrame();
  const std::string folder = ::testing::TempDir() + "bubblesim_film_" + std::to_string(getpid());
  ASSERT_EQ(system(("mkdir -p " + folder).c_str()), 0);
  const SimState<3>& state = run.pipeline.simulation.state();
  const FrameWriter<3> writer(folder, run.scene.output, state.grid);
  writer.write(state.interfaces, state.velocity, state.particles, FrameInfo{1, 0.25, "t", "h"},
               &state.film);
  openvdb::io::File file(writer.filmPathFor(1));
  file.open();
  const auto grid = openvdb::gridPtrCast<openvdb::points::PointDataGrid>(file.readGrid("film"));
  file.close();
  ASSERT_TRUE(grid);
  EXPECT_EQ(openvdb::points::pointCount(grid->tree()), state.film.size());
  const auto leaf = grid->tree().cbeginLeaf();
  ASSERT_TRUE(leaf);
  for (const char* name : {"P", "v", "id", "thickness", "surfactant", "pscale"})
    EXPECT_NE(leaf->attributeSet().find(name), openvdb::points::AttributeSet::INVALID_POS) << name;
  // Every thickness in the file is a particle's (float).
  openvdb::points::AttributeHandle<float> thickness(leaf->constAttributeArray("thickness"));
  openvdb::points::AttributeHandle<std::int64_t> id(leaf->constAttributeArray("id"));
  for (auto index = leaf->beginIndexOn(); index; ++index) {
    const std::int64_t p = id.get(*index);
    ASSERT_GE(p, 0);
    ASSERT_LT(p, static_cast<std::int64_t>(state.film.size()));
    EXPECT_EQ(thickness.get(*index), static_cast<float>(state.film.thickness[p]));
  }
  std::remove(writer.filmPathFor(1).c_str());
  std::remove(writer.pathFor(1).c_str());
  rmdir(folder.c_str());
}

// A checkpoint carries the film: the next frame is the same bit for bit.
TEST(TestFilmParticles3D, ACheckpointResumesTheFilm) {
  const json doc = rotatingBubble(3, "mlsls");
  FilmRun<3> first(doc);
  first.pipeline.simulation.advanceFrame();
  const std::vector<char> saved = first.pipeline.simulation.saveState();
  FilmRun<3> second(doc);
  second.pipeline.simulation.loadState(saved);
  first.pipeline.simulation.advanceFrame();
  second.pipeline.simulation.advanceFrame();
  ASSERT_EQ(first.film().size(), second.film().size());
  for (std::size_t p = 0; p < first.film().size(); ++p) {
    EXPECT_EQ(first.film().position[p], second.film().position[p]);
    EXPECT_EQ(first.film().id[p], second.film().id[p]);
  }
  EXPECT_EQ(first.film().thickness, second.film().thickness);
}

}  // namespace
}  // namespace bubblesim
