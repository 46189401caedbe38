// The curvature-of-a-circle measurement (docs/references.md §3, the paper's appendix E, issue #4),
// shared by tools/study_curvature.cpp and its CI variant
// (tests/validation/test_curvature_circle.cpp): the circle (sphere in 3D) of a scene at R/Δx =
// ratio, its centre moved by a sub-cell offset, the initial state as a run builds it (exact signed
// distances, MLSLS particles seeded at n_seed per interface cell), then the per-interface-face
// curvature each tracker's "interface_curvature" stage writes into SimState::interface_curvature
// (docs/method.md §5), against the exact value. Convention: the stages' curvature is the sum of
// principal curvatures, signed as ½(κ_hi − κ_lo) with κ > 0 for a convex region: exact ±1/R (2D),
// ±2/R (3D), + where the high-side cell is the bubble.
#pragma once

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "apps/pipeline/initial_state.h"
#include "core/regions/initial_interfaces.h"
#include "core/scene/scene_parser.h"
#include "core/sim/sim_state.h"
#include "core/flow/interface_fraction.h"
#include "cpu/tracking/levelset_tracker.h"
#include "cpu/tracking/mlsls_tracker.h"

namespace bubblesim::study {

struct FaceCurvature {
  int axis;
  double angle;  // of x_θ around the centre, degrees in [0, 360) (azimuth in 3D)
  double kappa, exact;
  double relError() const { return std::abs(kappa - exact) / std::abs(exact); }
};

struct CircleCase {
  double ratio = 8;              // R/Δx
  double offset[3] = {0, 0, 0};  // centre offset, in cells
  std::uint64_t seed = 1;        // the scene seed: the particles' sampling phase
  int dimension = 2;
  int cycles = 0;            // particle-to-grid + grid-to-particle passes before measuring (MLSLS)
  bool grid_seeded = false;  // seed on the grid's φ only, as reseeding does mid-run (no snapping
                             // onto the scene's exact shape)
};

// Case k of the sweep at R/Δx = ratio: a uniform centre offset in [−½, ½)Δx per axis and a
// sampling seed, from one stream per (seed, R/Δx, k), so cases reproduce in any sweep.
inline CircleCase randomCircleCase(std::uint64_t seed, double ratio, int k, int dimension) {
  CircleCase c;
  c.ratio = ratio;
  c.dimension = dimension;
  std::seed_seq sequence{seed, static_cast<std::uint64_t>(std::lround(1000 * ratio)),
                         static_cast<std::uint64_t>(k)};
  std::mt19937_64 rng(sequence);
  std::uniform_real_distribution<double> uniform(-0.5, 0.5);
  for (int a = 0; a < dimension; ++a) c.offset[a] = uniform(rng);
  c.seed = rng() % 2000000000;  // the scene parser takes seeds up to 2e9
  return c;
}

// The scene of `base` (its first region a circle) resized to R/Δx = c.ratio (resolution
// size_x/Δx) and centred at its centre + c.offset·Δx; a sphere of the same radius in 3D.
inline Scene circleScene(nlohmann::json doc, const CircleCase& c) {
  nlohmann::json& shape = doc["regions"][0]["shape"];
  const double radius = shape["radius"].get<double>();
  const double size = doc["domain"]["size"][0].get<double>();
  const double dx = radius / c.ratio;
  const int cells = static_cast<int>(std::lround(size / dx));
  std::vector<double> centre = shape["center"].get<std::vector<double>>();
  if (c.dimension == 3) {
    doc["dimension"] = 3;
    doc["domain"]["size"] = std::vector<double>(3, size);
    doc["domain"]["origin"] = std::vector<double>(3, 0.0);
    doc["gravity"] = std::vector<double>(3, 0.0);
    centre.resize(3, centre[0]);
    shape["type"] = "sphere";
  }
  doc["domain"]["resolution"] = cells;
  for (int a = 0; a < c.dimension; ++a) centre[a] += c.offset[a] * size / cells;
  shape["center"] = centre;
  doc["seed"] = c.seed;
  return parseScene(doc, "curvature_circle");
}

// Interface faces of `state` and the curvature stored on each (the stages' face criterion and
// x_θ of docs/method.md §5).
template <int D>
std::vector<FaceCurvature> faceCurvatures(const SimState<D>& state, const Vec<D>& centre,
                                          double radius, int bubble) {
  const Grid<D>& grid = state.grid;
  const InterfaceState<D>& in = state.interfaces;
  std::vector<FaceCurvature> out;
  for (int axis = 0; axis < D; ++axis) {
    const std::vector<float>& kappa = state.interface_curvature.component(axis);
    for (std::size_t f = 0; f < kappa.size(); ++f) {
      const Index<D> hi = grid.faceFromLinear(axis, f);
      if (hi[axis] == 0 || hi[axis] == grid.resolution()[axis]) continue;
      Index<D> lo = hi;
      lo[axis] -= 1;
      if (in.chi(lo) == in.chi(hi)) continue;
      const double theta = interfaceFraction(in.phi_global(lo), in.phi_global(hi));
      const Vec<D> x = (1 - theta) * grid.cellCenter(lo) + theta * grid.cellCenter(hi) - centre;
      double angle = std::atan2(x[1], x[0]) * 180.0 / M_PI;
      if (angle < 0) angle += 360.0;
      const double exact = (in.chi(hi) == bubble ? 1.0 : -1.0) * (D - 1) / radius;
      out.push_back({axis, angle, kappa[f], exact});
    }
  }
  return out;
}

struct CircleCurvatures {
  std::vector<FaceCurvature> levelset, mlsls;
  double position_error = 0;  // max |‖x − c‖ − R| / Δx of the particles the MLS fits use
  double normal_error = 0;    // max angle (radians) between their normals and the exact ones
};

// Both trackers' interface-face curvature on the same circle: level set by central differences
// of the exact signed distance (appendix E), MLS from the particles seeded on it.
template <int D>
CircleCurvatures measureCircle(const Scene& scene, const CircleCase& c) {
  SimState<D> state = makeInitialState<D>(scene);
  const Shape& shape = scene.regions.front().shape;
  Vec<D> centre;
  for (int a = 0; a < D; ++a) centre[a] = shape.center[a];
  const double radius = shape.radius;
  const int bubble = state.interfaces.chi(state.grid.cellContaining(centre));

  CircleCurvatures out;
  cpu::LevelSetCurvature<D>().run(state, 0.0);
  out.levelset = faceCurvatures(state, centre, radius, bubble);
  const cpu::MlslsSettings settings = cpu::MlslsSettings::fromScene(scene);
  // Seeds E_i (paper §4.2.3) as a run does: on φ_i, then onto the scene's exact shapes.
  cpu::ExactDistance<D> exact;
  if (!c.grid_seeded)
    exact = [&scene](int region, const Vec<D>& x) {
      return initialSignedDistance<D>(scene, region, x);
    };
  cpu::ParticleAdvection<D>(settings, exact).initialize(state);
  for (int k = 0; k < c.cycles; ++k) {
    cpu::ParticleToGrid<D>(settings).run(state, 0.0);
    cpu::GridToParticle<D>(settings, /*fit_curvatures=*/true).run(state, 0.0);
  }
  for (const ParticleSet<D>& set : state.particles)
    for (std::size_t p = 0; p < set.size(); ++p) {
      const Vec<D> d = set.position[p] - centre;
      out.position_error =
          std::max(out.position_error, std::abs(d.norm() - radius) / state.grid.dx());
      const double cosine = std::abs(set.normal[p].normalized().dot(d.normalized()));
      out.normal_error = std::max(out.normal_error, std::acos(std::min(1.0, cosine)));
    }
  cpu::MlsCurvature<D>(settings).run(state, 0.0);
  out.mlsls = faceCurvatures(state, centre, radius, bubble);
  return out;
}

}  // namespace bubblesim::study
