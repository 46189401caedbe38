#include "cpu/film/surface_sph.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <stdexcept>

#include "core/particles/neighbour_grid.h"
#include "core/particles/tangent_frame.h"
#include "cpu/film/surface_kernel.h"

namespace bubblesim::cpu {

template <int D>
SurfaceSph<D>::SurfaceSph(const std::vector<Vec<D>>& position, const std::vector<Vec<D>>& normal,
                          double support, SurfaceOperator kind) {
  if (position.size() != normal.size())
    throw std::invalid_argument("SurfaceSph: one normal per point");
  if (!(support > 0.0)) throw std::invalid_argument("SurfaceSph: the support must be > 0");
  support_ = support;
  buildNeighbours(position, normal, support);
  setSphWeights(support);
  if (kind == SurfaceOperator::kSph) return;
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(size());
  std::size_t fallbacks = 0;
#pragma omp parallel for schedule(dynamic, 256) reduction(+ : fallbacks)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    correctGradient(i, normal[i]);
    if (kind == SurfaceOperator::kLeastSquares && !setLeastSquaresWeights(i, normal[i], support))
      ++fallbacks;
  }
  fallbacks_ = fallbacks;
}

// Neighbour lists in two passes (count, then fill), each point's entries contiguous and in the
// neighbour grid's order; the number density on the way.
template <int D>
void SurfaceSph<D>::buildNeighbours(const std::vector<Vec<D>>& position,
                                    const std::vector<Vec<D>>& normal, double support) {
  const WendlandC2<D - 1> kernel{support};
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(position.size());
  // Bins of the support's size: a query visits 3^D of them.
  const Grid<D> bins(Vec<D>::Zero(), support, Index<D>::Ones());
  const NeighbourGrid<D> grid(bins, position);
  start_.assign(position.size() + 1, 0);
#pragma omp parallel for schedule(dynamic, 256)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    std::uint32_t count = 0;
    grid.forEachWithin(position[i], support, [&](std::int64_t j, double) { count += j != i; });
    start_[i + 1] = count;
  }
  for (std::ptrdiff_t i = 0; i < n; ++i) start_[i + 1] += start_[i];
  neighbours_.resize(start_.back());
  density_.assign(position.size(), 0.0);
  area_.assign(position.size(), 0.0);
#pragma omp parallel for schedule(dynamic, 256)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    std::uint32_t slot = start_[i];
    double density = kernel.value(0.0);
    grid.forEachWithin(position[i], support, [&](std::int64_t j, double) {
      if (j == i) return;
      Neighbour& e = neighbours_[slot++];
      e.j = static_cast<std::uint32_t>(j);
      const Vec<D> d = position[j] - position[i];
      e.offset = d - normal[i].dot(d) * normal[i];
      density += kernel.value(e.offset.norm());
    });
    density_[i] = density;
    area_[i] = 1.0 / density;
  }
}

template <int D>
void SurfaceSph<D>::setSphWeights(double support) {
  const WendlandC2<D - 1> kernel{support};
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(neighbours_.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t s = 0; s < n; ++s) {
    Neighbour& e = neighbours_[s];
    const double r = e.offset.norm();
    if (r > 0.0) {
      // ∇W_ij = −W'(r) x̃_ij / r points from x_i towards x_j (W' ≤ 0).
      const double slope = area_[e.j] * kernel.slope(r);
      e.grad = -slope / r * e.offset;
      e.laplace = -2.0 * slope / r;
    } else {
      e.grad.setZero();
      e.laplace = 0.0;
    }
  }
}

// L_i from M = Σ_j g_ij x̃_ijᵀ in tangent coordinates: for a linear f = c·x̃ the plain sum is
// M c, so L_i = M⁻¹. M is positive semi-definite (g_ij ∥ x̃_ij); where it is ill-conditioned
// (the neighbours on one line) the point keeps the plain weights.
template <int D>
void SurfaceSph<D>::correctGradient(std::size_t i, const Vec<D>& normal) {
  using Tangent = Eigen::Matrix<double, D - 1, D - 1>;
  const Eigen::Matrix<double, D, D - 1> e = frameFromNormal<D>(normal).template leftCols<D - 1>();
  Tangent m = Tangent::Zero();
  for (std::uint32_t s = start_[i]; s < start_[i + 1]; ++s)
    m +=
        (e.transpose() * neighbours_[s].grad) * (e.transpose() * neighbours_[s].offset).transpose();
  // Well conditioned: det M against (tr M / (D − 1))^(D − 1), the largest it can be.
  const double mean = m.trace() / (D - 1);
  if (!(mean > 0.0) || !(m.determinant() > 1e-3 * std::pow(mean, D - 1))) return;
  const Tangent inverse = m.inverse();
  for (std::uint32_t s = start_[i]; s < start_[i + 1]; ++s) {
    Neighbour& n = neighbours_[s];
    n.grad = e * (inverse * (e.transpose() * n.grad));
  }
}

// The weighted least-squares quadratic in ξ = x̃/h: basis [ξ, ξ²/2] (2D) or [ξ1, ξ2, ξ1²/2,
// ξ1ξ2, ξ2²/2] (3D) for f_j − f_i, weights W(|x̃_ij|). Coefficients c = A⁻¹ Σ_j W_j b_j (f_j − f_i)
// with A = Σ_j W_j b_j b_jᵀ, so neighbour j's share of c is A⁻¹ W_j b_j.
template <int D>
bool SurfaceSph<D>::setLeastSquaresWeights(std::size_t i, const Vec<D>& normal, double support) {
  constexpr int kBasis = D == 2 ? 2 : 5;
  using Basis = Eigen::Matrix<double, kBasis, 1>;
  const WendlandC2<D - 1> kernel{support};
  const Eigen::Matrix<double, D, D - 1> e = frameFromNormal<D>(normal).template leftCols<D - 1>();
  auto basis = [&](const Vec<D>& offset) {
    const Eigen::Matrix<double, D - 1, 1> xi = e.transpose() * offset / support;
    Basis b;
    if constexpr (D == 2)
      b << xi[0], 0.5 * xi[0] * xi[0];
    else
      b << xi[0], xi[1], 0.5 * xi[0] * xi[0], xi[0] * xi[1], 0.5 * xi[1] * xi[1];
    return b;
  };
  Eigen::Matrix<double, kBasis, kBasis> a = Eigen::Matrix<double, kBasis, kBasis>::Zero();
  int count = 0;
  for (std::uint32_t s = start_[i]; s < start_[i + 1]; ++s) {
    const double w = kernel.value(neighbours_[s].offset.norm());
    if (w <= 0.0) continue;
    const Basis b = basis(neighbours_[s].offset);
    a += w * b * b.transpose();
    ++count;
  }
  if (count < kBasis) return false;
  const Eigen::LDLT<Eigen::Matrix<double, kBasis, kBasis>> ldlt(a);
  if (ldlt.info() != Eigen::Success || !(ldlt.rcond() > 1e-8)) return false;
  const Eigen::Matrix<double, kBasis, kBasis> inverse =
      ldlt.solve(Eigen::Matrix<double, kBasis, kBasis>::Identity());
  for (std::uint32_t s = start_[i]; s < start_[i + 1]; ++s) {
    Neighbour& n = neighbours_[s];
    const Basis share = inverse * (kernel.value(n.offset.norm()) * basis(n.offset));
    n.grad = e * share.template head<D - 1>() / support;
    if constexpr (D == 2)
      n.laplace = share[1] / (support * support);
    else
      n.laplace = (share[2] + share[4]) / (support * support);
  }
  return true;
}

template <int D>
double SurfaceSph<D>::meanNeighbours() const {
  return area_.empty() ? 0.0 : static_cast<double>(neighbours_.size()) / area_.size();
}

template <int D>
std::vector<Vec<D>> SurfaceSph<D>::gradient(const std::vector<double>& f) const {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(size());
  std::vector<Vec<D>> out(size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    Vec<D> g = Vec<D>::Zero();
    for (std::uint32_t s = start_[i]; s < start_[i + 1]; ++s)
      g += (f[neighbours_[s].j] - f[i]) * neighbours_[s].grad;
    out[i] = g;
  }
  return out;
}

template <int D>
std::vector<double> SurfaceSph<D>::divergence(const std::vector<Vec<D>>& v) const {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(size());
  std::vector<double> out(size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    double d = 0.0;
    for (std::uint32_t s = start_[i]; s < start_[i + 1]; ++s)
      d += (v[neighbours_[s].j] - v[i]).dot(neighbours_[s].grad);
    out[i] = d;
  }
  return out;
}

template <int D>
std::vector<double> SurfaceSph<D>::laplacian(const std::vector<double>& f) const {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(size());
  std::vector<double> out(size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    double l = 0.0;
    for (std::uint32_t s = start_[i]; s < start_[i + 1]; ++s)
      l += (f[neighbours_[s].j] - f[i]) * neighbours_[s].laplace;
    out[i] = l;
  }
  return out;
}

template class SurfaceSph<2>;
template class SurfaceSph<3>;

}  // namespace bubblesim::cpu
