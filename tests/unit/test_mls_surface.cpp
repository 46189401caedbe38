// MLSLS appendix A/B building blocks: the MLS fit, Newton projection, band reconstruction and
// grid-to-particle reseeding (issue #4 unit tests).
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <random>
#include <type_traits>

#include "core/flow/views_of.h"
#include "core/grid/mac_field.h"
#include "cpu/tracking/mls_surface.h"
#include "cpu/tracking/mlsls_tracker.h"

namespace bubblesim::cpu {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Exact signed distance of a sphere/circle stored in a box level set around it.
template <int D>
RegionalLevelSet<D> sphereLevelSet(const Grid<D>& grid, const Vec<D>& centre, double radius,
                                   float band) {
  RegionalLevelSet<D> phi(grid, Index<D>::Zero(), grid.resolution(), band);
  phi.forEachCell([&](const Index<D>& c) {
    phi.set(c, static_cast<float>((grid.cellCenter(c) - centre).norm() - radius));
  });
  return phi;
}

template <int D>
Grid<D> unitGrid(int n) {
  return Grid<D>(Vec<D>::Zero(), 1.0 / n, Index<D>::Constant(n));
}

// Particles exactly on a circle (2D) or sphere (3D) of radius R = 6Δx, random orientation.
template <int D>
ParticleSet<D> particlesOnSphere(const Vec<D>& centre, double radius, int count,
                                 std::mt19937& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  ParticleSet<D> set;
  for (int k = 0; k < count; ++k) {
    Vec<D> dir;
    for (int a = 0; a < D; ++a) dir[a] = normal(rng);
    dir.normalize();
    set.add(centre + radius * dir, dir);
  }
  return set;
}

// `count` particles on a circle or sphere around the centre of a 32^D grid, with their bins
// (built in place: the bins keep a pointer to the positions).
template <int D>
struct SampledSphere {
  SampledSphere(double dx, double radius, int count, std::mt19937& rng)
      : grid(Vec<D>::Zero(), dx, Index<D>::Constant(32)),
        centre(Vec<D>::Constant(0.5)),
        set(particlesOnSphere<D>(centre, radius, count, rng)),
        bins(grid, set.position) {}
  SampledSphere(const SampledSphere&) = delete;

  Grid<D> grid;
  Vec<D> centre;
  ParticleSet<D> set;
  NeighbourGrid<D> bins;
};

// The circle-consistent model reproduces a circle and a sphere (curvature and position), where
// the appendix's quadratic is biased by its fit of the t⁴ term (about +0.11 (r_MLS/R)²); its e
// is the fixed point e = m(β) of its definition (half the mean second derivative of P), solved
// in closed form, also at R = 2.5Δx (r_MLS/R = 0.8).
TEST(TestMlsSurface, CircleConsistentFitReproducesCirclesAndSpheres) {
  std::mt19937 rng(11);
  const double dx = 1.0 / 32;
  auto check = [&](auto dimension, double radius) {
    constexpr int D = decltype(dimension)::value;
    const SampledSphere<D> sphere(dx, radius, D == 2 ? 400 : 6000, rng);
    const ParticleSet<D>& set = sphere.set;
    const NeighbourGrid<D>& bins = sphere.bins;
    const Vec<D>& centre = sphere.centre;
    const double exact = (D - 1) / radius;
    for (std::size_t p = 0; p < 20; ++p) {
      const Vec<D> x = set.position[p] + 0.3 * dx * set.normal[p];
      const MlsFit<D> fit = fitMls(set, bins, p, 2 * dx, dx);
      ASSERT_EQ(fit.degree, 2);
      const auto& b = fit.circle_beta;
      const double m = D == 2 ? b[2] : 0.5 * (b[3] + b[5]);
      EXPECT_NEAR(fit.circle, m, 1e-12 * std::abs(m)) << "D " << D << " particle " << p;
      const MlsProjection<D> circle = projectOntoMls(fit, x, MlsModel::kCircleConsistent);
      const MlsProjection<D> quadratic = projectOntoMls(fit, x);
      EXPECT_NEAR(circle.curvature, exact, 1e-6 * exact) << "D " << D << " particle " << p;
      EXPECT_NEAR((circle.point - centre).norm(), radius, 1e-6 * dx);
      EXPECT_NEAR(circle.distance, 0.3 * dx, 1e-6 * dx);
      // The quadratic's bias, for contrast: the test would not tell the models apart otherwise.
      EXPECT_GT(quadratic.curvature - exact, 2e-3 * exact) << "D " << D << " particle " << p;
    }
  };
  for (double radius : {6 * dx, 2.5 * dx}) {
    check(std::integral_constant<int, 2>(), radius);
    check(std::integral_constant<int, 3>(), radius);
  }
}

// Neighbours that cannot determine a quadratic: on two crossing lines of the tangent plane
// (ξ1ξ2 = 0 for all) the fit falls back to linear, on one line to the tangent plane.
TEST(TestMlsSurface, FitFallsBackWhereTheNeighboursCannotDetermineTheBasis) {
  const double dx = 0.1;
  const Grid<3> grid(Vec<3>::Constant(-1), dx, Index<3>::Constant(20));
  auto fitOf = [&](bool cross) {
    ParticleSet<3> set;
    set.add(Vec<3>::Zero(), Vec<3>(0, 0, 1));
    for (int k = -6; k <= 6; ++k) {
      if (k == 0) continue;
      const double t = k * 0.25 * dx;
      set.add(Vec<3>(t, 0, 0.02 * t), Vec<3>(0, 0, 1));
      if (cross) set.add(Vec<3>(0, t, -0.03 * t), Vec<3>(0, 0, 1));
    }
    const NeighbourGrid<3> bins(grid, set.position);
    return fitMls(set, bins, 0, 2 * dx, dx);
  };
  EXPECT_EQ(fitOf(true).degree, 1);
  EXPECT_EQ(fitOf(false).degree, 0);
}

// The projection's clamp to the neighbours' extent (appendix B, eq. 3) is the same whether the
// fit keeps their convex hull or all of them.
TEST(TestMlsSurface, ClampIsTheSameWithTheHullOrAllNeighbours) {
  std::mt19937 rng(17);
  const double dx = 1.0 / 32;
  const SampledSphere<3> sphere(dx, 6 * dx, 6000, rng);
  const ParticleSet<3>& set = sphere.set;
  const NeighbourGrid<3>& bins = sphere.bins;
  std::normal_distribution<double> gauss;
  int clamped = 0;
  for (std::size_t p = 0; p < 40; ++p) {
    const MlsFit<3> hull = fitMls(set, bins, p, 2 * dx, dx, MlsExtent::kHull);
    const MlsFit<3> all = fitMls(set, bins, p, 2 * dx, dx, MlsExtent::kPoints);
    EXPECT_LT(hull.extent.size(), all.extent.size());
    const Vec<3> x = set.position[p] + 3 * dx * Vec<3>(gauss(rng), gauss(rng), gauss(rng));
    const MlsProjection<3> a = projectOntoMls(hull, x), b = projectOntoMls(all, x);
    EXPECT_EQ(a.point, b.point) << p;
    EXPECT_EQ(a.clamped, b.clamped) << p;
    clamped += a.clamped ? 1 : 0;
  }
  EXPECT_GT(clamped, 5);  // the points reach past the neighbours often enough to tell
}

// Seeds on the grid's φ lie off the circle by the interpolation error; snapping onto the exact
// distance puts them on it with exact normals, and leaves alone a particle whose Newton would
// carry it away (here: a distance whose zero is a cell away).
TEST(TestMlsSurface, SnapToExactSurfaceMovesSeedsOntoTheCircle) {
  const Grid<2> grid = unitGrid<2>(32);
  const double dx = grid.dx(), radius = 5.3 * dx;
  const Vec<2> centre(0.51, 0.48);
  ParticleSet<2> set =
      seedParticles(sphereLevelSet(grid, centre, radius, 4.5 * dx), grid, MlslsSettings(), 1, 0);
  ASSERT_GT(set.size(), 100u);
  double before = 0;
  for (const Vec<2>& x : set.position)
    before = std::max(before, std::abs((x - centre).norm() - radius));
  EXPECT_GT(before, 1e-6 * dx);  // the grid seeding's error: the test can tell
  const auto circle = [&](std::size_t, const Vec<2>& x) { return (x - centre).norm() - radius; };
  EXPECT_EQ(snapToExactSurface<2>(circle, dx, set), set.size());
  for (std::size_t p = 0; p < set.size(); ++p) {
    const Vec<2> d = set.position[p] - centre;
    EXPECT_LT(std::abs(d.norm() - radius), 1e-10 * dx);
    EXPECT_GT(set.normal[p].dot(d.normalized()), 1 - 1e-9);
  }
  const std::vector<Vec<2>> kept = set.position;
  const auto far = [&](std::size_t, const Vec<2>& x) { return (x - centre).norm() - radius - dx; };
  EXPECT_EQ(snapToExactSurface<2>(far, dx, set), 0u);
  EXPECT_EQ(set.position, kept);
}

TEST(TestMlsSurface, FitReproducesAnExactQuadratic2D) {
  // Points on y = 0.3 + 0.2 x + 1.5 x² (a quadratic graph in the frame of the particle at the
  // origin, normal +y), spacing dx/8.
  const double dx = 0.05;
  ParticleSet<2> set;
  auto height = [](double x) { return 0.3 * 0.05 + 0.2 * x + 1.5 * x * x; };
  for (int k = -20; k <= 20; ++k) {
    const double x = k * dx / 8;
    const Vec<2> n = Vec<2>(-(0.2 + 3.0 * x), 1.0).normalized();
    set.add(Vec<2>(x, height(x)), n);
  }
  const Grid<2> grid(Vec<2>(-1, -1), dx, Index<2>(40, 40));
  const NeighbourGrid<2> bins(grid, set.position);
  const std::size_t centre = 20;
  // The frame at the centre particle is tilted by its normal, so the fitted h is the same curve
  // in rotated coordinates: check geometry, not coefficients.
  const MlsFit<2> fit = fitMls(set, bins, centre, 2 * dx, dx);
  ASSERT_EQ(fit.degree, 2);
  for (double x : {-0.04, -0.01, 0.0, 0.02, 0.035}) {
    const Vec<2> on(x, height(x));
    const MlsProjection<2> p = projectOntoMls(fit, on);
    // A tilted parabola is not a graph over the tilted axis exactly: allow the fit's O(ξ³).
    EXPECT_LT((p.point - on).norm(), 1e-3 * dx) << x;
  }
  // Curvature at the vertex region against κ = y'' / (1 + y'²)^{3/2}, sign: region below.
  const double x0 = set.position[centre][0];
  const double exact = -3.0 / std::pow(1 + std::pow(0.2 + 3.0 * x0, 2), 1.5);
  EXPECT_NEAR(projectOntoMls(fit, set.position[centre]).curvature, exact, 2e-2 * std::abs(exact));
}

TEST(TestMlsSurface, FitReproducesAnAxisAlignedQuadratic3D) {
  // Particles on z = β·b exactly, normals +z at the centre particle: the fit must return β.
  const double dx = 0.1;
  const double beta[6] = {0.0, 0.1, -0.2, 0.8, 0.3, -0.5};  // in units of dx
  auto h = [&](double u, double v) {
    return beta[0] + beta[1] * u + beta[2] * v + beta[3] * u * u + beta[4] * u * v +
           beta[5] * v * v;
  };
  ParticleSet<3> set;
  set.add(Vec<3>::Zero(), Vec<3>(0, 0, 1));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uni(-1.8, 1.8);
  for (int k = 0; k < 120; ++k) {
    const double u = uni(rng), v = uni(rng);
    set.add(Vec<3>(u * dx, v * dx, h(u, v) * dx), Vec<3>(0, 0, 1));
  }
  const Grid<3> grid(Vec<3>::Constant(-1), dx, Index<3>::Constant(20));
  const NeighbourGrid<3> bins(grid, set.position);
  MlsFit<3> fit = fitMls(set, bins, 0, 2 * dx, dx);
  ASSERT_EQ(fit.degree, 2);
  // The frame's tangents are some rotation about +z: compare h at points instead of β.
  for (int k = 0; k < 10; ++k) {
    const double u = 0.5 * uni(rng), v = 0.5 * uni(rng);
    const Vec<3> on(u * dx, v * dx, h(u, v) * dx);
    EXPECT_LT(std::abs(projectOntoMls(fit, on).distance), 1e-9 * dx);
  }
}

TEST(TestMlsSurface, NewtonProjectionOntoCircleAndSphere) {
  const int n = 32;
  {
    const Grid<2> grid = unitGrid<2>(n);
    const double dx = grid.dx(), radius = 8 * dx;
    const Vec<2> centre(0.5, 0.5);
    const RegionalLevelSet<2> phi = sphereLevelSet(grid, centre, radius, 4.5 * dx);
    MlslsSettings settings;
    const ParticleSet<2> set = seedParticles(phi, grid, settings, 1, 0);
    const NeighbourGrid<2> bins(grid, set.position);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> angle(0, 2 * kPi), offset(-1.5, 1.5);
    for (int k = 0; k < 50; ++k) {
      const double t = angle(rng);
      const Vec<2> dir(std::cos(t), std::sin(t));
      const Vec<2> x = centre + (radius + offset(rng) * dx) * dir;
      const std::size_t p = static_cast<std::size_t>(bins.closest(x, 3 * dx));
      const MlsFit<2> fit = fitMls(set, bins, p, 2 * dx, dx);
      const MlsProjection<2> proj = projectOntoMls(fit, x);
      // Newton converged: the offset is along the fit's normal, and the point is on the fit.
      const Vec<2> off = x - proj.point;
      EXPECT_LT(std::abs(off.dot(Vec<2>(-proj.normal[1], proj.normal[0]))), 1e-6 * dx);
      EXPECT_LT(std::abs(std::abs(proj.distance) - off.norm()), 1e-9 * dx);
      // ... and it lands on the circle to the fit's accuracy.
      EXPECT_LT(std::abs((proj.point - centre).norm() - radius), 1e-2 * dx);
      EXPECT_NEAR(proj.curvature, 1.0 / radius, 0.05 / radius);
    }
  }
  {
    const Grid<3> grid = unitGrid<3>(24);
    const double dx = grid.dx(), radius = 6 * dx;
    const Vec<3> centre(0.5, 0.5, 0.5);
    const RegionalLevelSet<3> phi = sphereLevelSet(grid, centre, radius, 4.5 * dx);
    MlslsSettings settings;
    settings.particles_per_cell = 16;
    const ParticleSet<3> set = seedParticles(phi, grid, settings, 1, 0);
    const NeighbourGrid<3> bins(grid, set.position);
    std::mt19937 rng(7);
    std::normal_distribution<double> gauss;
    for (int k = 0; k < 30; ++k) {
      const Vec<3> dir = Vec<3>(gauss(rng), gauss(rng), gauss(rng)).normalized();
      const Vec<3> x = centre + (radius + 0.7 * dx) * dir;
      const std::size_t p = static_cast<std::size_t>(bins.closest(x, 3 * dx));
      const MlsProjection<3> proj = projectOntoMls(fitMls(set, bins, p, 2 * dx, dx), x);
      const Vec<3> off = x - proj.point;
      EXPECT_LT(off.cross(proj.normal).norm(), 1e-6 * dx);
      EXPECT_LT(std::abs((proj.point - centre).norm() - radius), 1e-2 * dx);
      EXPECT_NEAR(proj.curvature, 2.0 / radius, 0.1 / radius);
    }
  }
}

TEST(TestMlsSurface, SphereBandReconstructionMatchesExactDistance) {
  const Grid<3> grid = unitGrid<3>(32);
  const double dx = grid.dx(), radius = 8 * dx;
  const Vec<3> centre(0.51, 0.48, 0.5);
  const float band = static_cast<float>(4.5 * dx);
  const RegionalLevelSet<3> exact = sphereLevelSet(grid, centre, radius, band);
  MlslsSettings settings;
  settings.particles_per_cell = 16;
  const ParticleSet<3> set = seedParticles(exact, grid, settings, 1, 0);
  RegionalLevelSet<3> phi;
  reconstructLevelSet(set, grid, band, settings, false, exact, phi);
  double worst = 0.0;
  std::size_t checked = 0;
  phi.forEachCell([&](const Index<3>& c) {
    const double d = (grid.cellCenter(c) - centre).norm() - radius;
    if (std::abs(d) > 4 * dx) return;
    worst = std::max(worst, std::abs(phi.value(c) - d));
    ++checked;
  });
  EXPECT_GT(checked, 1000u);
  EXPECT_LT(worst, 1e-2 * dx);
  // Far from the band: +band outside, -band inside.
  EXPECT_EQ(phi.value(grid.cellContaining(centre)), -band);
}

// A short sheet of stray particles beyond a circle, normals towards it: past the sheet's far
// side the closest particle's normal says "inside" up to r_CP away, where the circle's previous
// level set says "outside" by several cells. At rest the interface cannot have moved there:
// with the travel given, those cells keep their side (without it they do not: the claim that
// the overlap fix used to turn into a new piece of bubble).
TEST(TestMlsSurface, FarBandCellsKeepTheirSideWhereTheInterfaceCannotHaveMoved) {
  const Grid<2> grid = unitGrid<2>(48);
  const double dx = grid.dx(), radius = 6 * dx;
  const Vec<2> centre(0.5, 0.5);
  const float band = static_cast<float>(4.5 * dx);
  const RegionalLevelSet<2> exact = sphereLevelSet(grid, centre, radius, band);
  MlslsSettings settings;
  ParticleSet<2> set = seedParticles(exact, grid, settings, 1, 0);
  for (int k = -3; k <= 3; ++k)
    set.add(Vec<2>(centre[0] + radius + 3 * dx, centre[1] + 0.1 * k * dx), Vec<2>(-1.0, 0.0));
  const MacField<2> at_rest(grid);
  const InterfaceTravel travel{constView(at_rest), 0.01};
  auto wrongSides = [&](const InterfaceTravel* given) {
    RegionalLevelSet<2> phi;
    reconstructLevelSet(set, grid, band, settings, false, exact, phi, given);
    int wrong = 0;
    phi.forEachCell([&](const Index<2>& c) {
      const double d = (grid.cellCenter(c) - centre).norm() - radius;
      if (d > 0.5 * dx && phi.value(c) < 0) ++wrong;
    });
    return wrong;
  };
  EXPECT_GT(wrongSides(nullptr), 3);
  EXPECT_EQ(wrongSides(&travel), 0);
}

// A bath filling the bottom of the domain below y = 0.6 (the walls bound it; its particles
// sample only its top): cells deeper than the band keep their inside side, the whole bath is
// kept (before, the box stopped a band below the surface and the bath lost everything deeper).
TEST(TestMlsSurface, ABathKeepsItsInteriorBeyondTheBand) {
  const Grid<2> grid = unitGrid<2>(48);
  const double dx = grid.dx(), level = 0.6;
  const float band = static_cast<float>(4.5 * dx);
  RegionalLevelSet<2> bath(grid, Index<2>::Zero(), grid.resolution(), band);
  bath.forEachCell([&](const Index<2>& c) {
    bath.set(c, static_cast<float>(std::clamp(grid.cellCenter(c)[1] - level, -4.5 * dx, 4.5 * dx)));
  });
  MlslsSettings settings;
  const ParticleSet<2> set = seedParticles(bath, grid, settings, 1, 0);
  RegionalLevelSet<2> phi;
  reconstructLevelSet(set, grid, band, settings, false, bath, phi);
  EXPECT_EQ(phi.value(Index<2>(24, 0)), -band);  // the bottom row, 28 cells below the top
  EXPECT_NEAR(enclosedVolume(phi, grid), level, 1e-3);
}

TEST(TestMlsSurface, ReseedingKeepsEveryInterfaceCellPopulated) {
  const Grid<2> grid = unitGrid<2>(48);
  const double dx = grid.dx(), radius = 10 * dx;
  const Vec<2> centre(0.5, 0.52);
  const float band = static_cast<float>(4.5 * dx);
  const RegionalLevelSet<2> exact = sphereLevelSet(grid, centre, radius, band);
  MlslsSettings settings;
  ParticleSet<2> set = seedParticles(exact, grid, settings, 1, 0);
  // Thin the set heavily on one side, as a stretching flow would.
  std::vector<char> keep(set.size(), 1);
  for (std::size_t p = 0; p < set.size(); ++p)
    if (set.position[p][0] > centre[0] && p % 5 != 0) keep[p] = 0;
  set.keep(keep);
  RegionalLevelSet<2> phi;
  reconstructLevelSet(set, grid, band, settings, false, exact, phi);
  correctParticles(phi, grid, settings, 1, 1, set);
  const NeighbourGrid<2> bins(grid, set.position);
  // Every interface cell (the circle within Δx/2 of its centre) has at least n_seed/2 particles
  // within Δx of its centre: the sampling density reseeding maintains.
  std::size_t interface_cells = 0;
  for (int j = 0; j < 48; ++j)
    for (int i = 0; i < 48; ++i) {
      const Index<2> c(i, j);
      if (!(std::abs((grid.cellCenter(c) - centre).norm() - radius) < 0.5 * dx)) continue;
      ++interface_cells;
      int near = 0;
      bins.forEachWithin(grid.cellCenter(c), dx, [&](std::uint32_t, double) { ++near; });
      EXPECT_GE(2 * near, settings.particles_per_cell) << i << "," << j;
    }
  EXPECT_GT(interface_cells, 50u);
  // And every particle sits on the circle (the thinned side's fits rest on a fifth of the
  // particles: 5e-2·Δx there, 1e-3·Δx on the full side).
  for (const Vec<2>& x : set.position)
    EXPECT_LT(std::abs((x - centre).norm() - radius), (x[0] > centre[0] ? 5e-2 : 1e-3) * dx);
}

}  // namespace
}  // namespace bubblesim::cpu

namespace bubblesim::cpu {
namespace {

// Grid-to-particle taking particle-to-grid's fits (SimState::particle_own_fit) ends where fitting
// every particle again ends: same particles, normals and curvatures. The points' and the hull's
// extents clamp a projection alike up to rounding (a 3D hull may drop a point within rounding of
// an edge), so the comparison allows 1e-12.
template <int D>
void expectSharedFitsMatchRefits(int cells, double radius_cells) {
  const Grid<D> grid = unitGrid<D>(cells);
  const double dx = grid.dx();
  Vec<D> centre = Vec<D>::Constant(0.5);
  centre[1] = 0.52;
  const float band = static_cast<float>(4.5 * dx);
  const RegionalLevelSet<D> exact = sphereLevelSet(grid, centre, radius_cells * dx, band);
  MlslsSettings settings;
  const ParticleSet<D> seeded = seedParticles(exact, grid, settings, 1, 0);
  RegionalLevelSet<D> phi;
  std::vector<OwnFit<D>> own;
  reconstructLevelSet(seeded, grid, band, settings, false, exact, phi, nullptr, &own);
  std::size_t shared = 0;
  for (const OwnFit<D>& f : own) shared += f.valid ? 1 : 0;
  EXPECT_GT(shared, seeded.size() / 4);
  ParticleSet<D> refit = seeded, taken = seeded;
  std::vector<double> refit_curvature, taken_curvature;
  correctParticles(phi, grid, settings, 1, 1, refit, &refit_curvature);
  correctParticles(phi, grid, settings, 1, 1, taken, &taken_curvature, &own);
  ASSERT_EQ(refit.size(), taken.size());
  for (std::size_t p = 0; p < refit.size(); ++p) {
    EXPECT_LT((refit.position[p] - taken.position[p]).norm(), 1e-12 * dx) << p;
    EXPECT_LT((refit.normal[p] - taken.normal[p]).norm(), 1e-12) << p;
    if (!std::isnan(refit_curvature[p])) {
      EXPECT_NEAR(refit_curvature[p], taken_curvature[p], 1e-12 / dx) << p;
    }
  }
}

TEST(TestMlsSurface, GridToParticleTakingParticleToGridsFitsMatchesFittingAgain) {
  expectSharedFitsMatchRefits<2>(48, 10);
  expectSharedFitsMatchRefits<3>(32, 8);
}

}  // namespace
}  // namespace bubblesim::cpu
