#include "cpu/tracking/mls_surface.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace bubblesim::cpu {
namespace {

template <int D>
Eigen::Matrix<double, D, D> frameFromNormal(const Vec<D>& n) {
  Eigen::Matrix<double, D, D> r;
  if constexpr (D == 2) {
    r.col(0) = Vec<2>(-n[1], n[0]);
    r.col(1) = n;
  } else {
    // e1 perpendicular to n, built from the axis least aligned with n.
    int axis = 0;
    for (int a = 1; a < 3; ++a)
      if (std::abs(n[a]) < std::abs(n[axis])) axis = a;
    Vec<3> e = Vec<3>::Zero();
    e[axis] = 1.0;
    const Vec<3> e1 = n.cross(e).normalized();
    r.col(0) = e1;
    r.col(1) = n.cross(e1);
    r.col(2) = n;
  }
  return r;
}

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

// h, ∇h and ∇∇h of the fit at s (appendix A.2), in scaled coordinates; with the circle term,
// of h = P + e·P².
template <int D>
void heightDerivatives(const MlsFit<D>& fit, const typename MlsFit<D>::Tangent& s, double& h,
                       typename MlsFit<D>::Tangent& g,
                       Eigen::Matrix<double, D - 1, D - 1>& hessian) {
  const auto& b = fit.beta;
  h = b.dot(basis<D>(s));
  if constexpr (D == 2) {
    g[0] = b[1] + 2 * b[2] * s[0];
    hessian(0, 0) = 2 * b[2];
  } else {
    g[0] = b[1] + 2 * b[3] * s[0] + b[4] * s[1];
    g[1] = b[2] + b[4] * s[0] + 2 * b[5] * s[1];
    hessian << 2 * b[3], b[4], b[4], 2 * b[5];
  }
  if (fit.circle != 0.0) {
    const double e = fit.circle, factor = 1 + 2 * e * h;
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

// Convex hull (Andrew's monotone chain) of 2D points; 1D: the two extremes.
template <int D>
std::vector<typename MlsFit<D>::Tangent> tangentialHull(
    std::vector<typename MlsFit<D>::Tangent> points) {
  using T = typename MlsFit<D>::Tangent;
  if (points.empty()) return points;
  if constexpr (D == 2) {
    auto [lo, hi] = std::minmax_element(points.begin(), points.end(),
                                        [](const T& a, const T& b) { return a[0] < b[0]; });
    return {*lo, *hi};
  } else {
    std::sort(points.begin(), points.end(),
              [](const T& a, const T& b) { return a[0] < b[0] || (a[0] == b[0] && a[1] < b[1]); });
    if (points.size() < 3) return points;
    auto cross = [](const T& o, const T& a, const T& b) {
      return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
    };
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

}  // namespace

template <int D>
MlsFit<D> fitMls(const ParticleSet<D>& set, const NeighbourGrid<D>& neighbours, std::size_t p,
                 double radius, double dx, MlsModel model) {
  using Tangent = typename MlsFit<D>::Tangent;
  constexpr int kBasis = MlsFit<D>::kBasis;
  MlsFit<D> fit;
  fit.origin = set.position[p];
  fit.scale = dx;
  const Vec<D> n = set.normal[p].normalized();
  fit.frame = frameFromNormal<D>(n);
  fit.beta.setZero();

  std::vector<Tangent> tangential;
  std::vector<double> height, weight;
  const double r2 = radius * radius;
  neighbours.forEachWithin(fit.origin, radius, [&](std::uint32_t q, double d2) {
    if (set.normal[q].dot(n) <= 0) return;
    const Vec<D> xi = fit.frame.transpose() * (set.position[q] - fit.origin) / dx;
    const double w = std::pow(1.0 - d2 / r2, 3);
    tangential.push_back(xi.template head<D - 1>());
    height.push_back(xi[D - 1]);
    weight.push_back(w);
  });
  const int count = static_cast<int>(tangential.size());
  fit.neighbours = count;
  fit.hull = tangentialHull<D>(tangential);

  // Quadratic, then linear, then the tangent plane (β = 0) when the neighbours cannot tell.
  for (int columns : {kBasis, D}) {
    if (count < columns + 1) continue;
    Eigen::MatrixXd a(count, columns);
    Eigen::VectorXd rhs(count);
    for (int i = 0; i < count; ++i) {
      const double sw = std::sqrt(weight[static_cast<std::size_t>(i)]);
      a.row(i) = sw * basis<D>(tangential[static_cast<std::size_t>(i)]).head(columns).transpose();
      rhs[i] = sw * height[static_cast<std::size_t>(i)];
    }
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(a);
    qr.setThreshold(1e-8);
    if (qr.rank() < columns) continue;
    fit.beta.head(columns) = qr.solve(rhs);
    fit.degree = columns == kBasis ? 2 : 1;
    if (model == MlsModel::kCircleConsistent && fit.degree == 2) {
      // Fixed point on P = h − e·h², e from the previous P: each pass shrinks e's error by
      // about 0.11·(r_MLS/R)² (0.03 at r_MLS/R = 1/2), so it runs until e settles; β is the
      // solve with the stored e.
      for (int pass = 0; pass < 12; ++pass) {
        const double e = meanQuadraticCoefficient<D>(fit.beta);
        const bool settled = pass > 0 && std::abs(e - fit.circle) <= 1e-14 * std::abs(e);
        if (settled) break;
        fit.circle = e;
        for (int i = 0; i < count; ++i) {
          const double h = height[static_cast<std::size_t>(i)];
          rhs[i] = std::sqrt(weight[static_cast<std::size_t>(i)]) * (h - e * h * h);
        }
        fit.beta = qr.solve(rhs);
      }
    }
    return fit;
  }
  fit.degree = 0;
  return fit;
}

template <int D>
MlsProjection<D> projectOntoMls(const MlsFit<D>& fit, const Vec<D>& x) {
  using Tangent = typename MlsFit<D>::Tangent;
  using Square = Eigen::Matrix<double, D - 1, D - 1>;
  const Vec<D> xi = fit.frame.transpose() * (x - fit.origin) / fit.scale;
  const Tangent t = xi.template head<D - 1>();
  const double z = xi[D - 1];
  Tangent s = t;
  double h = 0;
  Tangent g;
  Square hess;
  // The largest extent of the neighbours along direction s (appendix B, eq. 3).
  bool clamped = false;
  auto clampToNeighbours = [&](Tangent& v) {
    const double length = v.norm();
    if (length == 0 || fit.hull.empty()) return;
    const Tangent dir = v / length;
    double extent = 0.0;
    for (const Tangent& q : fit.hull) extent = std::max(extent, q.dot(dir));
    clamped = length > extent;
    if (clamped) v = dir * extent;
  };
  clampToNeighbours(s);
  for (int iteration = 0; iteration < 20; ++iteration) {
    heightDerivatives(fit, s, h, g, hess);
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
  heightDerivatives(fit, s, h, g, hess);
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
                             double, MlsModel);
template MlsFit<3> fitMls<3>(const ParticleSet<3>&, const NeighbourGrid<3>&, std::size_t, double,
                             double, MlsModel);
template MlsProjection<2> projectOntoMls<2>(const MlsFit<2>&, const Vec<2>&);
template MlsProjection<3> projectOntoMls<3>(const MlsFit<3>&, const Vec<3>&);

}  // namespace bubblesim::cpu
