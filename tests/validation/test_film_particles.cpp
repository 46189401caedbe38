// The interfacial flow's film particles (/interfacial_flow, cpu/film/interfacial_flow.h,
// docs/method.md §6) on small scenes of the real pipeline: they are seeded on the interface at
// the scene's spacing with the film's volume and surfactant, stay on it while a prescribed
// rotation carries them, keep every particle's volume and surfactant, go to the frame's
// _film file (read back with OpenVDB), and resume from a checkpoint bit for bit.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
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
#include "cpu/film/film_flow.h"
#include "cpu/film/film_seeding.h"
#include "cpu/film/interface_projection.h"

namespace bubblesim {
namespace {

using json = nlohmann::json;

constexpr double kRadius = 0.25, kThickness = 5e-7, kSurfactant = 2e-8;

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
// from 20% (the projected lattice) to 6.4%; the test asks for at most half the 20%.
TEST(TestFilmParticles3D, TheSeededFilmIsEvenedOut) {
  FilmRun<3> run(rotatingBubble(3, "levelset"));
  const std::vector<double>& a = run.film().area;
  const double mean = sum<3>(a) / a.size();
  double var = 0.0;
  for (double x : a) var += (x - mean) * (x - mean);
  EXPECT_LT(std::sqrt(var / a.size()) / mean, 0.1);
}

// Four frames of the rotation (a sixth of a turn), the film without surfactant (so without a
// Marangoni force). The paper's film moves with the normal part of u_G and its own u⊤ only, so
// a purely tangential flow leaves it in place: no particle lost, each keeps its volume, stays
// within 0.01 cells of the tracked interface, and moves less than a tenth of a cell.
TEST_P(TestFilmParticles, ATangentialFlowLeavesTheFilmInPlace) {
  json doc = rotatingBubble(3, GetParam());
  doc["interfacial_flow"]["surfactant"] = 0.0;
  FilmRun<3> run(doc);
  const FilmParticles<3> start = run.film();
  FrameStats stats;
  for (int f = 0; f < 4; ++f) stats = run.pipeline.simulation.advanceFrame();
  const FilmParticles<3>& film = run.film();
  ASSERT_EQ(film.size(), start.size());
  EXPECT_EQ(film.volume, start.volume);
  EXPECT_EQ(film.surfactant, start.surfactant);
  EXPECT_EQ(stats.diagnostics.at("interfacial_flow.lost_volume"), 0.0);
  EXPECT_EQ(stats.diagnostics.at("interfacial_flow.volume"), sum<3>(start.volume));
  double off_interface = 0.0, moved = 0.0;
  for (std::size_t p = 0; p < film.size(); ++p) {
    const Vec<3>& x = film.position[p];
    off_interface = std::max(
        off_interface, std::abs(cpu::closestInterface(run.pipeline.simulation.state().interfaces,
                                                      run.pipeline.simulation.state().grid, x)
                                    .psi) *
                           32);
    moved = std::max(moved, (x - start.position[p]).norm() * 32);
  }
  EXPECT_LT(off_interface, 0.01);
  EXPECT_LT(moved, 0.1);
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

// A standing Marangoni wave on a circular film (R = 1, 512 particles, at rest): Γ = Γ₀(1 + ε cos
// 2θ) with η uniform. Linearised, ∂u/∂t = −(2R̄T/(ρη₀))Γ₀∂γ'/∂s and ∂γ'/∂t = −∂u/∂s give the wave
// equation with c² = 2R̄TΓ₀/(ρη₀), so the mode's amplitude goes as cos(ωt) with ω = 2c/R. Stepped
// as the stage does (half a kick, move by u⊤, back onto the circle, geometry, half a kick) at half
// the film's limit; the amplitude's first zero must come at a quarter period, within 5%. It comes
// 2.8% early: the symmetric SPH force is not consistent to that (docs/validation.md "Film flow":
// a least-squares gradient of Γ came within 0.3%, but let particle-scale noise grow).
TEST(TestFilmFlow, AMarangoniWaveOnACircleHasTheLinearSpeed) {
  const int n = 512;
  const double radius = 1.0, eta = 1e-6, gamma = 1e-6, eps = 0.01;
  const double spacing = 2.0 * kPi * radius / n;
  cpu::FilmFlowConstants<2> k;
  k.rt = 8.314462618 * 293.15;
  k.density = 1000.0;
  FilmParticles<2> film;
  for (int i = 0; i < n; ++i) {
    const double t = 2.0 * kPi * i / n;
    film.position.push_back(radius * Vec<2>(std::cos(t), std::sin(t)));
    film.normal.push_back(Vec<2>(std::cos(t), std::sin(t)));
    film.velocity.push_back(Vec<2>::Zero());
    film.id.push_back(i);
  }
  film.volume.assign(n, 0.0);
  film.surfactant.assign(n, 0.0);
  cpu::updateFilmGeometry(film, spacing);
  for (int i = 0; i < n; ++i) {
    const double t = 2.0 * kPi * i / n;
    film.volume[i] = eta * film.area[i];
    film.surfactant[i] = gamma * (1.0 + eps * std::cos(2.0 * t)) * film.area[i];
  }
  cpu::updateFilmGeometry(film, spacing);
  // The cos 2θ part of Γ/Γ₀ − 1, by angle.
  auto amplitude = [&] {
    double a = 0.0, norm = 0.0;
    for (std::size_t i = 0; i < film.size(); ++i) {
      const double t = std::atan2(film.position[i][1], film.position[i][0]);
      a += (film.concentration[i] / gamma - 1.0) * std::cos(2.0 * t);
      norm += std::cos(2.0 * t) * std::cos(2.0 * t);
    }
    return a / norm;
  };
  const double c = std::sqrt(2.0 * k.rt * gamma / (k.density * eta));
  const double omega = 2.0 * c / radius, quarter = 0.5 * kPi / omega;
  const double dt = 0.5 * cpu::filmTimeStepLimit(film, spacing, k).dt;
  double t = 0.0, before = amplitude(), zero = -1.0;
  EXPECT_NEAR(before, eps, 1e-3 * eps);
  while (t < 2.0 * quarter && zero < 0.0) {
    cpu::accelerateFilm(film, cpu::filmOperators(film, spacing), k, 0.5 * dt);
    for (std::size_t i = 0; i < film.size(); ++i) {
      film.position[i] = (film.position[i] + dt * film.velocity[i]).normalized() * radius;
      film.normal[i] = film.position[i] / radius;
      film.velocity[i] -= film.normal[i].dot(film.velocity[i]) * film.normal[i];
    }
    const cpu::SurfaceSph<2> operators = cpu::filmOperators(film, spacing);
    cpu::updateFilmGeometry(film, operators);
    cpu::accelerateFilm(film, operators, k, 0.5 * dt);
    t += dt;
    const double now = amplitude();
    if (before > 0.0 && now <= 0.0) zero = t - dt * now / (now - before);
    before = now;
  }
  ASSERT_GT(zero, 0.0);
  std::printf("Marangoni wave, %d particles: first zero at %.5f of the quarter period\n", n,
              zero / quarter);
  EXPECT_NEAR(zero / quarter, 1.0, 0.05);
  double volume = 0.0;
  for (double v : film.volume) volume += v;
  EXPECT_NEAR(volume / (eta * 2.0 * kPi * radius), 1.0, 0.01);
}

// Where a film particle starting at rest at θ₀ from the apex is at time t: R θ'' = g sin θ
// (free fall along the sphere), by RK4 in small steps.
double fallenAngle(double theta0, double k, double t) {
  const int steps = 2000;
  const double h = t / steps;
  double theta = theta0, omega = 0.0;
  auto accel = [&](double a) { return k * k * std::sin(a); };
  for (int i = 0; i < steps; ++i) {
    const double k1t = omega, k1w = accel(theta);
    const double k2t = omega + 0.5 * h * k1w, k2w = accel(theta + 0.5 * h * k1t);
    const double k3t = omega + 0.5 * h * k2w, k3w = accel(theta + 0.5 * h * k2t);
    const double k4t = omega + h * k3w, k4w = accel(theta + h * k3t);
    theta += h / 6 * (k1t + 2 * k2t + 2 * k3t + k4t);
    omega += h / 6 * (k1w + 2 * k2w + 2 * k3w + k4w);
  }
  return theta;
}

// Drainage without surfactant on a resting bubble: the film falls along the sphere. The film
// inside the cap of angle Θ about the apex at time t is what started inside θ₀ with
// θ(t; θ₀) = Θ, so its thickness, volume over area, is η₀(1 − cos θ₀)/(1 − cos Θ)
// (docs/validation.md "Film flow"; η₀/cosh²(t sqrt(g/R)) for a small cap). The cap of 0.6 rad,
// at t = 0.1 and 0.2 s: within 5% (the particles in the cap: ±3% by their count).
TEST(TestFilmFlow3D, TheFilmDrainsFromTheApexAsFreeFallAlongTheSphere) {
  json doc = rotatingBubble(3, "levelset");
  doc["velocity"]["prescribed"] = {{"x", "0"}, {"y", "0"}, {"z", "0"}};
  doc["gravity"] = {0.0, -9.81, 0.0};
  doc["time"] = {{"fps", 20}, {"frames", 4}, {"cfl", 1}};
  doc["interfacial_flow"] = {{"thickness", kThickness}, {"surfactant", 0.0}, {"spacing", 0.35}};
  FilmRun<3> run(doc);
  const double k = std::sqrt(9.81 / kRadius), cap = 0.6;
  const double cap_area = 2.0 * kPi * kRadius * kRadius * (1.0 - std::cos(cap));
  for (int f = 1; f <= 4; ++f) {
    run.pipeline.simulation.advanceFrame();
    if (f % 2) continue;
    const double t = 0.05 * f;
    double lo = 0.0, hi = cap;  // θ₀ with θ(t; θ₀) = cap, by bisection
    for (int i = 0; i < 60; ++i) {
      const double mid = 0.5 * (lo + hi);
      (fallenAngle(mid, k, t) < cap ? lo : hi) = mid;
    }
    const double expected = kThickness * (1.0 - std::cos(lo)) / (1.0 - std::cos(cap));
    double volume = 0.0;
    int count = 0;
    for (std::size_t p = 0; p < run.film().size(); ++p) {
      const Vec<3> r = (run.film().position[p] - Vec<3>::Constant(0.5)).normalized();
      if (std::acos(std::clamp(r[1], -1.0, 1.0)) > cap) continue;
      volume += run.film().volume[p];
      ++count;
    }
    ASSERT_GT(count, 100);
    std::printf(
        "drainage, t = %.2f s: %d particles in the cap, thickness %.4f of the theory's "
        "(%.4f eta_0)\n",
        t, count, volume / cap_area / expected, expected / kThickness);
    EXPECT_NEAR(volume / cap_area / expected, 1.0, 0.05) << "t = " << t;
  }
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
