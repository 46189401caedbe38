#include "core/regions/ellipsoid_distance.h"

#include <algorithm>
#include <cmath>

namespace bubblesim {

// The closest point x of the surface Σ (x_i/e_i)² = 1 to y (taken into the first orthant by
// symmetry) is x_i = e_i² y_i / (λ + e_i²) for the Lagrange multiplier λ > −e_m², e_m the
// smallest semi-axis, that puts x on the surface. With s = λ + e_m²,
//   F(s) = Σ (e_i y_i / (s + e_i² − e_m²))² − 1
// falls strictly from +∞ to −1 on s > 0 when y_m > 0: F(e_m y_m) ≥ 0 (the m term alone is ≥ 1)
// and F(|(e_i y_i)|) ≤ 0 (every denominator is ≥ s). Bisection between the two finds its root
// to the last bit; halving geometrically while the bracket spans decades keeps s's relative
// precision when s is tiny (y near the plane y_m = 0 inside, where x_m = e_m² y_m / s ≠ 0).
// y_m = 0 itself is moved to 1e-14·e_m, which moves the distance by at most that (it is
// 1-Lipschitz) and keeps one formula for every point.
template <int D>
double ellipsoidSignedDistance(const Vec<D>& semi_axes, const Vec<D>& y) {
  const Vec<D> e = semi_axes;
  Vec<D> z = y.cwiseAbs();
  int m = 0;
  for (int a = 1; a < D; ++a)
    if (e[a] < e[m]) m = a;
  z[m] = std::max(z[m], 1e-14 * e[m]);
  Vec<D> shift;  // e_i² − e_m² ≥ 0
  for (int a = 0; a < D; ++a) shift[a] = e[a] * e[a] - e[m] * e[m];
  const auto excess = [&](double s) {
    double sum = 0.0;
    for (int a = 0; a < D; ++a) {
      const double q = e[a] * z[a] / (s + shift[a]);
      sum += q * q;
    }
    return sum - 1.0;
  };
  double lo = e[m] * z[m], hi = e.cwiseProduct(z).norm();
  for (int it = 0; it < 2200 && lo < hi; ++it) {
    const double mid = hi > 4.0 * lo ? std::sqrt(lo * hi) : 0.5 * (lo + hi);
    if (!(mid > lo && mid < hi)) break;  // the bracket is two adjacent doubles
    (excess(mid) > 0.0 ? lo : hi) = mid;
  }
  const double s = 0.5 * (lo + hi);
  Vec<D> x;
  for (int a = 0; a < D; ++a) x[a] = e[a] * e[a] * z[a] / (s + shift[a]);
  const double distance = (x - z).norm();
  const bool inside = y.cwiseQuotient(e).squaredNorm() < 1.0;
  return inside ? -distance : distance;
}

template double ellipsoidSignedDistance<2>(const Vec<2>&, const Vec<2>&);
template double ellipsoidSignedDistance<3>(const Vec<3>&, const Vec<3>&);

}  // namespace bubblesim
