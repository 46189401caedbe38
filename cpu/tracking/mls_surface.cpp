#include "cpu/tracking/mls_surface.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <utility>

#include "core/particles/tangent_frame.h"

namespace bubblesim::cpu {
namespace {

// Basis b(ξ⊤) of appendix A.1; the first D entries form the linear basis.
template <int D>
Eigen::Matrix<double, MlsFit<D>::kBasis, 1> basis(const typename MlsFit<D>::Tangent& s) {
  Eigen::Matrix<double, MlsFit<D>::kBasis, 1> b;
  if constexpr (D == 2) {
    b << 1.0, s[0], s[0] * s[0];
  } else {
    b << 1.0, s[0], s[1], s[0] * s[0], s[0] * s[1], s[1] * s[1];
  }
  return b;
}

// Half the mean of the second derivatives of P = β·b: c of the circle z = c(|ξ⊤|² + z²).
template <int D>
double meanQuadraticCoefficient(const Eigen::Matrix<double, MlsFit<D>::kBasis, 1>& b) {
  if constexpr (D == 2) {
    return b[2];
  } else {
    return 0.5 * (b[3] + b[5]);
  }
}

// h, ∇h and ∇∇h of h = β·b at s (appendix A.2), in scaled coordinates; with a circle term
// e ≠ 0, of h = P + e·P².
template <int D>
void heightDerivatives(const Eigen::Matrix<double, MlsFit<D>::kBasis, 1>& b, double e,
                       const typename MlsFit<D>::Tangent& s, double& h,
                       typename MlsFit<D>::Tangent& g,
                       Eigen::Matrix<double, D - 1, D - 1>& hessian) {
  h = b.dot(basis<D>(s));
  if constexpr (D == 2) {
    g[0] = b[1] + 2 * b[2] * s[0];
    hessian(0, 0) = 2 * b[2];
  } else {
    g[0] = b[1] + 2 * b[3] * s[0] + b[4] * s[1];
    g[1] = b[2] + b[4] * s[0] + 2 * b[5] * s[1];
    hessian << 2 * b[3], b[4], b[4], 2 * b[5];
  }
  if (e != 0.0) {
    const double factor = 1 + 2 * e * h;
    hessian = factor * hessian + 2 * e * g * g.transpose();
    g *= factor;
    h += e * h * h;
  }
}

// Mean curvature of the graph ξ⊥ = h(ξ⊤) for the normal +ξ⊥ (region below the graph), scaled.
template <int D>
double graphCurvature(const typename MlsFit<D>::Tangent& g,
                      const Eigen::Matrix<double, D - 1, D - 1>& hessian) {
  const double q = 1.0 + g.squaredNorm();
  double numerator;
  if constexpr (D == 2) {
    numerator = hessian(0, 0);
  } else {
    numerator = (1 + g[1] * g[1]) * hessian(0, 0) - 2 * g[0] * g[1] * hessian(0, 1) +
                (1 + g[0] * g[0]) * hessian(1, 1);
  }
  return -numerator / (q * std::sqrt(q));
}

// Convex hull (Andrew's monotone chain) of 2D points; 1D: the two extremes. In 2D the points
// strictly inside the octagon of the extreme points in eight directions are dropped first
// (Akl-Toussaint): they are no hull vertices, and the sort then sees a fraction of the points.
template <int D>
std::vector<typename MlsFit<D>::Tangent> tangentialHull(
    std::vector<typename MlsFit<D>::Tangent>& points) {
  using T = typename MlsFit<D>::Tangent;
  if (points.empty()) return {};
  if constexpr (D == 2) {
    auto [lo, hi] = std::minmax_element(points.begin(), points.end(),
                                        [](const T& a, const T& b) { return a[0] < b[0]; });
    return {*lo, *hi};
  } else {
    auto cross = [](const T& o, const T& a, const T& b) {
      return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
    };
    if (points.size() > 16) {
      // Extremes of x, x + y, y, y − x (max, then min), one branch-free pass; the first of
      // equals wins.
      double best[8];
      std::size_t at[8] = {};
      for (int k = 0; k < 8; ++k)
        best[k] = k < 4 ? -std::numeric_limits<double>::infinity()
                        : std::numeric_limits<double>::infinity();
      for (std::size_t n = 0; n < points.size(); ++n) {
        const T& q = points[n];
        const double v[4] = {q[0], q[0] + q[1], q[1], q[1] - q[0]};
        for (int k = 0; k < 4; ++k) {
          const bool above = v[k] > best[k], below = v[k] < best[k + 4];
          best[k] = above ? v[k] : best[k];
          at[k] = above ? n : at[k];
          best[k + 4] = below ? v[k] : best[k + 4];
          at[k + 4] = below ? n : at[k + 4];
        }
      }
      T octagon[8];
      for (int k = 0; k < 8; ++k) octagon[k] = points[at[k]];
      // Counter-clockwise: a point is strictly inside when it is left of every edge by more than
      // rounding (an edge of two equal vertices keeps every point): e × q > e × a for edge
      // a → b, e = b − a. Most points are nearer the origin (the fit's own particle) than every
      // edge's line and pass at once.
      double ex[8], ey[8], offset[8], inner2 = std::numeric_limits<double>::infinity();
      for (int k = 0; k < 8; ++k) {
        const T& a = octagon[k];
        const T& b = octagon[(k + 1) % 8];
        ex[k] = b[0] - a[0];
        ey[k] = b[1] - a[1];
        offset[k] = ex[k] * a[1] - ey[k] * a[0];
        const double length2 = ex[k] * ex[k] + ey[k] * ey[k];
        if (length2 == 0) {
          offset[k] = std::numeric_limits<double>::infinity();
          continue;
        }
        const double inner = -offset[k] / std::sqrt(length2);  // signed distance of the origin
        inner2 = std::min(inner2, inner > 0 ? inner * inner : 0.0);
        offset[k] += 1e-12 * (std::abs(offset[k]) + length2);
      }
      inner2 *= 1.0 - 1e-9;
      // Branch-free compaction of the candidates (the test's outcome is data-dependent).
      std::size_t kept = 0;
      for (std::size_t n = 0; n < points.size(); ++n) {
        const T q = points[n];
        bool inside = true;
        for (int k = 0; k < 8; ++k) inside &= ex[k] * q[1] - ey[k] * q[0] > offset[k];
        inside |= q.squaredNorm() < inner2;
        points[kept] = q;
        kept += inside ? 0 : 1;
      }
      points.resize(kept);
    }
    std::sort(points.begin(), points.end(),
              [](const T& a, const T& b) { return a[0] < b[0] || (a[0] == b[0] && a[1] < b[1]); });
    if (points.size() < 3) return points;
    std::vector<T> hull(2 * points.size());
    std::size_t k = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      while (k >= 2 && cross(hull[k - 2], hull[k - 1], points[i]) <= 0) --k;
      hull[k++] = points[i];
    }
    for (std::size_t i = points.size() - 1, t = k + 1; i > 0; --i) {
      while (k >= t && cross(hull[k - 2], hull[k - 1], points[i - 1]) <= 0) --k;
      hull[k++] = points[i - 1];
    }
    hull.resize(k - 1);
    return hull;
  }
}

// The weighted least-squares system of the fit in normal-equation form, accumulated over the
// neighbours: G = Σ w b bᵀ and the moments Σ w h b and Σ w h² b (the second serves
// the circle-consistent model, whose right-hand side h − e·h² is linear in e).
template <int D>
struct NormalEquations {
  static constexpr int kBasis = MlsFit<D>::kBasis;
  double lower[kBasis * (kBasis + 1) / 2] = {};  // G's lower triangle, row by row
  Eigen::Matrix<double, kBasis, 1> height = Eigen::Matrix<double, kBasis, 1>::Zero();
  Eigen::Matrix<double, kBasis, 1> height2 = Eigen::Matrix<double, kBasis, 1>::Zero();

  // Adds the neighbours (ξ⊤, ξ⊥, w) two at a time: the sums run in two lanes (packed SIMD
  // without reassociating a single sum), joined at the end.
  void add(const std::vector<typename MlsFit<D>::Tangent>& tangential,
           const std::vector<double>& heights, const std::vector<double>& weights) {
    using Lane = Eigen::Array2d;
    Lane g[kBasis * (kBasis + 1) / 2], m1[kBasis], m2[kBasis];
    for (Lane& v : g) v.setZero();
    for (int i = 0; i < kBasis; ++i) m1[i] = m2[i] = Lane::Zero();
    const std::size_t count = tangential.size(), pairs = count / 2;
    auto accumulate = [&](const Lane* b, const Lane& h, const Lane& w) {
      int k = 0;
      for (int i = 0; i < kBasis; ++i) {
        const Lane wb = w * b[i];
        for (int j = 0; j <= i; ++j) g[k++] += wb * b[j];
        m1[i] += (w * h) * b[i];
        m2[i] += (w * h * h) * b[i];
      }
    };
    for (std::size_t n = 0; n < 2 * pairs; n += 2) {
      const auto& a = tangential[n];
      const auto& c = tangential[n + 1];
      Lane b[kBasis];
      b[0] = Lane::Ones();
      if constexpr (D == 2) {
        b[1] = Lane(a[0], c[0]);
        b[2] = b[1] * b[1];
      } else {
        b[1] = Lane(a[0], c[0]);
        b[2] = Lane(a[1], c[1]);
        b[3] = b[1] * b[1];
        b[4] = b[1] * b[2];
        b[5] = b[2] * b[2];
      }
      accumulate(b, Lane(heights[n], heights[n + 1]), Lane(weights[n], weights[n + 1]));
    }
    if (count % 2 == 1) {  // the last one alone, in lane 0
      const std::size_t n = count - 1;
      const Eigen::Matrix<double, kBasis, 1> single = basis<D>(tangential[n]);
      Lane b[kBasis];
      for (int i = 0; i < kBasis; ++i) b[i] = Lane(single[i], 0.0);
      accumulate(b, Lane(heights[n], 0.0), Lane(weights[n], 0.0));
    }
    for (int k = 0; k < kBasis * (kBasis + 1) / 2; ++k) lower[k] = g[k].sum();
    for (int i = 0; i < kBasis; ++i) {
      height[i] = m1[i].sum();
      height2[i] = m2[i].sum();
    }
  }
  // The leading `Columns` × `Columns` block of G.
  template <int Columns>
  Eigen::Matrix<double, Columns, Columns> gram() const {
    Eigen::Matrix<double, Columns, Columns> g;
    int k = 0;
    for (int i = 0; i < Columns; ++i) {
      for (int j = 0; j <= i; ++j) g(i, j) = g(j, i) = lower[k + j];
      k += i + 1;
    }
    return g;
  }
};

// A pivot of the fit's Gram matrix at or below this fraction of the largest counts as zero: the
// basis is rank-deficient for these neighbours (they lie on a line, or too few are spread out).
// On the Gram matrix it is the square of a threshold of 1e-6 on the design matrix's R factor.
constexpr double kRankThreshold = 1e-12;

// Solves the leading `Columns` × `Columns` block of the normal equations for each right-hand side
// (pivoted LDLᵀ); false when that block is rank-deficient.
template <int D, int Columns>
bool solveLeading(const NormalEquations<D>& system,
                  std::initializer_list<std::pair<const Eigen::Matrix<double, MlsFit<D>::kBasis, 1>*,
                                                  Eigen::Matrix<double, MlsFit<D>::kBasis, 1>*>>
                      solves) {
  const Eigen::LDLT<Eigen::Matrix<double, Columns, Columns>> ldlt(
      system.template gram<Columns>());
  if (ldlt.info() != Eigen::Success) return false;
  const auto pivots = ldlt.vectorD();
  const double largest = pivots.maxCoeff();
  if (!(largest > 0) || !(pivots.minCoeff() > kRankThreshold * largest)) return false;
  for (const auto& [rhs, out] : solves) {
    out->setZero();
    out->template head<Columns>() = ldlt.solve(rhs->template head<Columns>());
  }
  return true;
}

}  // namespace

template <int D>
MlsFit<D> fitMls(const ParticleSet<D>& set, const NeighbourGrid<D>& neighbours, std::size_t p,
                 double radius, double dx, MlsExtent extent) {
  using Tangent = typename MlsFit<D>::Tangent;
  using Coefficients = Eigen::Matrix<double, MlsFit<D>::kBasis, 1>;
  constexpr int kBasis = MlsFit<D>::kBasis;
  MlsFit<D> fit;
  fit.origin = set.position[p];
  fit.scale = dx;
  const Vec<D> n = set.normal[p].normalized();
  fit.frame = frameFromNormal<D>(n);
  fit.beta.setZero();
  fit.circle_beta.setZero();

  // The neighbours' tangential coordinates, heights and weights (one buffer per thread, reused).
  static thread_local std::vector<Tangent> tangential;
  static thread_local std::vector<double> heights, weights;
  tangential.clear();
  heights.clear();
  weights.clear();
  // ξ = Rᵀ(x_q − x_p)/Δx and the weight (1 − d²/r²)³, with the divisions taken out of the loop.
  const Eigen::Matrix<double, D, D> to_local = fit.frame.transpose() / dx;
  const double inverse_r2 = 1.0 / (radius * radius);
  neighbours.forEachWithin(fit.origin, radius, [&](std::uint32_t q, double d2) {
    if (set.normal[q].dot(n) <= 0) return;
    const Vec<D> xi = to_local * (set.position[q] - fit.origin);
    const double t = 1.0 - d2 * inverse_r2;
    tangential.push_back(xi.template head<D - 1>());
    heights.push_back(xi[D - 1]);
    weights.push_back(t * t * t);
  });
  NormalEquations<D> system;
  system.add(tangential, heights, weights);
  const int count = static_cast<int>(tangential.size());
  fit.neighbours = count;
  fit.extent = extent == MlsExtent::kHull ? tangentialHull<D>(tangential) : tangential;

  // Quadratic, then linear, then the tangent plane (β = 0) when the neighbours cannot tell.
  Coefficients beta2;
  if (count >= kBasis + 1 &&
      solveLeading<D, kBasis>(system, {{&system.height, &fit.beta}, {&system.height2, &beta2}})) {
    fit.degree = 2;
    fit.circle_beta = fit.beta;
    // P = h − e·h² with e = m(P) (meanQuadraticCoefficient, linear in β): β(e) = β_h − e·β_h²,
    // so the fixed point e = m(β_h) − e·m(β_h²) is e = m(β_h) / (1 + m(β_h²)). (Iterating it
    // contracts by −m(β_h²) per pass, about 0.11·(r_MLS/R)²: slowly or not at all where few
    // neighbours see a large curvature.) m(β_h²) fits h² ≥ 0 and is positive unless the fit
    // is wild; there the plain quadratic stands.
    const double m1 = meanQuadraticCoefficient<D>(fit.beta);
    const double m2 = meanQuadraticCoefficient<D>(beta2);
    if (1.0 + m2 > 0.5) {
      fit.circle = m1 / (1.0 + m2);
      fit.circle_beta -= fit.circle * beta2;
    }
    return fit;
  }
  if (count >= D + 1 && solveLeading<D, D>(system, {{&system.height, &fit.beta}})) {
    fit.degree = 1;
    fit.circle_beta = fit.beta;
    return fit;
  }
  fit.degree = 0;
  return fit;
}

template <int D>
MlsProjection<D> projectOntoMls(const MlsFit<D>& fit, const Vec<D>& x, MlsModel model) {
  using Tangent = typename MlsFit<D>::Tangent;
  using Square = Eigen::Matrix<double, D - 1, D - 1>;
  const bool circle = model == MlsModel::kCircleConsistent;
  const auto& beta = circle ? fit.circle_beta : fit.beta;
  const double e = circle ? fit.circle : 0.0;
  const Vec<D> xi = fit.frame.transpose() * (x - fit.origin) / fit.scale;
  const Tangent t = xi.template head<D - 1>();
  const double z = xi[D - 1];
  Tangent s = t;
  double h = 0;
  Tangent g;
  Square hess;
  // The largest extent of the neighbours along direction s (appendix B, eq. 3); the scan stops
  // at the first neighbour at least as far out as v (no clamp).
  bool clamped = false;
  auto clampToNeighbours = [&](Tangent& v) {
    const double length = v.norm();
    if (length == 0 || fit.extent.empty()) return;
    const Tangent dir = v / length;
    double extent = 0.0;
    for (const Tangent& q : fit.extent) {
      extent = std::max(extent, q.dot(dir));
      if (extent >= length) break;
    }
    clamped = length > extent;
    if (clamped) v = dir * extent;
  };
  clampToNeighbours(s);
  for (int iteration = 0; iteration < 20; ++iteration) {
    heightDerivatives<D>(beta, e, s, h, g, hess);
    const double r = z - h;
    const Tangent gradient = -(t - s) - r * g;
    Square m = Square::Identity() + g * g.transpose() - r * hess;
    Eigen::LLT<Square> llt(m);
    if (llt.info() != Eigen::Success) llt.compute(Square::Identity() + g * g.transpose());
    const Tangent step = -llt.solve(gradient);
    s += step;
    clampToNeighbours(s);
    if (step.norm() < 1e-12) break;
  }
  heightDerivatives<D>(beta, e, s, h, g, hess);
  Vec<D> local;
  local.template head<D - 1>() = s;
  local[D - 1] = h;
  Vec<D> local_normal;
  local_normal.template head<D - 1>() = -g;
  local_normal[D - 1] = 1.0;
  local_normal.normalize();
  MlsProjection<D> out;
  out.point = fit.origin + fit.frame * local * fit.scale;
  out.normal = fit.frame * local_normal;
  const Vec<D> offset = xi - local;
  const double side = offset.dot(local_normal);
  out.distance = (side < 0 ? -1.0 : 1.0) * offset.norm() * fit.scale;
  out.curvature = graphCurvature<D>(g, hess) / fit.scale;
  out.clamped = clamped;
  return out;
}

template MlsFit<2> fitMls<2>(const ParticleSet<2>&, const NeighbourGrid<2>&, std::size_t, double,
                             double, MlsExtent);
template MlsFit<3> fitMls<3>(const ParticleSet<3>&, const NeighbourGrid<3>&, std::size_t, double,
                             double, MlsExtent);
template MlsProjection<2> projectOntoMls<2>(const MlsFit<2>&, const Vec<2>&, MlsModel);
template MlsProjection<3> projectOntoMls<3>(const MlsFit<3>&, const Vec<3>&, MlsModel);

}  // namespace bubblesim::cpu
