// \brief The MLS surface of MLSLS appendix A: at a particle p, a local frame R = [e_1.., n_p]
// and a height function h(ξ⊤) = β·b(ξ⊤) with the quadratic basis b = [1, ξ1, ξ1²] (2D) or
// [1, ξ1, ξ2, ξ1², ξ1ξ2, ξ2²] (3D), fitted by weighted least squares over the neighbours within
// r_MLS whose normals face the same way (n_q·n_p > 0, appendix B "Local MLS Surface Fitting"):
// double precision, the normal equations accumulated in one pass and solved by pivoted LDLᵀ
// with a rank test. Projection of a point onto the fit by
// Newton's method on |ξ⊤ − s|² + (ξ⊥ − h(s))² (appendix A.2) with the projected-point
// adjustment of appendix B (eq. 3); curvature and normal from the fit.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/grid/grid.h"
#include "core/particles/neighbour_grid.h"
#include "core/particles/particle_set.h"

namespace bubblesim::cpu {

template <int D>
struct MlsFit {
  static constexpr int kBasis = D == 2 ? 3 : 6;
  using Tangent = Eigen::Matrix<double, D - 1, 1>;

  Vec<D> origin = Vec<D>::Zero();         // x_p
  Eigen::Matrix<double, D, D> frame;      // columns: tangents, then n_p
  Eigen::Matrix<double, kBasis, 1> beta;  // MlsModel::kQuadratic: h = β·b, in units of scale
  // MlsModel::kCircleConsistent: h = P + e·h² with P = circle_beta·b and e = circle (scaled);
  // circle_beta = beta and e = 0 where the model does not apply (degree < 2, a wild fit).
  Eigen::Matrix<double, kBasis, 1> circle_beta;
  double circle = 0.0;
  double scale = 1.0;  // Δx: coordinates are ξ / scale
  int degree = -1;     // 2 quadratic, 1 linear, 0 plane; -1 none
  int neighbours = 0;   // particles the fit used
  // The neighbours' ξ⊤/scale that bound the projection's tangential clamp: their convex hull
  // or all of them (MlsExtent); the clamp is the same either way.
  std::vector<Tangent> extent;

  bool valid() const { return degree >= 0; }
};

// Where a point projects onto the fit.
template <int D>
struct MlsProjection {
  Vec<D> point;      // x_proj (world)
  Vec<D> normal;     // unit normal of the fit at x_proj, oriented like n_p
  double distance;   // signed: > 0 on the side n_p points to
  double curvature;  // mean curvature (sum of principal curvatures) at x_proj, > 0 convex
  bool clamped;      // the tangential adjustment (appendix B eq. 3) bound the solution
};

// Which surface of a fit a projection evaluates (one fit holds both: the same least-squares
// system with two right-hand sides).
enum class MlsModel {
  kQuadratic,  // the appendix's h = P(ξ⊤) = β·b: reproduces a quadratic exactly
  // h = P + e·h² with e = half the mean of P's second derivatives, the fixed point of
  // P = h − e·h² (solved in closed form): reproduces a circle or sphere exactly (z = c(|ξ⊤|² + z²)), where the
  // quadratic's curvature is biased by +0.11·(r_MLS/R)² (its fit of the circle's t⁴ term;
  // docs/validation/curvature_circle.md). Evaluated as h ≈ P + e·P² (exact at s = 0, off by
  // ~2e²P³ away from it: the curvature stage evaluates each fit at its own particle). Exact for
  // spheres, not for other surfaces in 3D: e is the mean of the two principal coefficients, so a
  // cylinder keeps half of the quadratic's bias.
  kCircleConsistent,
};

// How a fit keeps its neighbours' tangential extent for the projection's clamp (appendix B,
// eq. 3): as their convex hull, worth its cost where one fit projects many points
// (particle-to-grid's band cells), or as the points themselves where it projects one (a
// particle's own normal and curvature, a reseeded particle).
enum class MlsExtent { kHull, kPoints };

// Fits the MLS surface at particle p of `set` over the neighbours within `radius` (r_MLS), both
// models. Falls back to a linear fit, then to the tangent plane of n_p, when the neighbours
// cannot determine a quadratic (too few, or rank-deficient).
template <int D>
MlsFit<D> fitMls(const ParticleSet<D>& set, const NeighbourGrid<D>& neighbours, std::size_t p,
                 double radius, double dx, MlsExtent extent = MlsExtent::kHull);

// Closest point of the fit to x (Newton, ≤ 20 iterations, with the tangential clamp).
template <int D>
MlsProjection<D> projectOntoMls(const MlsFit<D>& fit, const Vec<D>& x,
                                MlsModel model = MlsModel::kQuadratic);

}  // namespace bubblesim::cpu
