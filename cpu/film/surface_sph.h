// \brief Differential operators on a sampled curve (2D) or surface (3D): the codimension-1
// operators of the paper's appendix C after MELP (Deng et al. 2022), and two consistent
// variants (docs/method.md §6, "Surface operators"). The points x_i carry unit normals n_i. Each
// neighbour within the support h is seen in i's tangent plane, x̃_ij = (I − n_i n_iᵀ)(x_j − x_i),
// and weighed by the Wendland kernel W of the manifold's dimension (cpu/film/surface_kernel.h).
// Every operator is a sum over the neighbours with weights g_ij (tangent at i) and l_ij:
//   ∇_s f_i = Σ_j (f_j − f_i) g_ij,  ∇_s·v_i = Σ_j (v_j − v_i)·g_ij,  ∇²_s f_i = Σ_j (f_j − f_i)
//   l_ij.
// The operator kind sets the weights:
//   kSph           the paper's: g = A_j ∇W_ij, l = A_j 2|∇W_ij|/|x̃_ij| (Brookshaw), A_j = 1/δ_j.
//   kCorrectedSph  g = L_i A_j ∇W_ij, L_i = (Σ_j A_j ∇W_ij x̃_ijᵀ)⁻¹ on the tangent plane (Bonet
//                  and Lok 1999): exact gradient and divergence of a linear field; l as kSph.
//   kLeastSquares  the kernel-weighted least-squares quadratic f_j − f_i ≈ c·b(ξ_j) in tangent
//                  coordinates ξ: g and l are j's shares of its first derivatives and of
//                  f_uu + f_vv. Exact for quadratics on the plane. At x_i the metric's first
//                  derivatives vanish in these coordinates, so f_uu + f_vv is the
//                  Laplace–Beltrami there (and ∂_u v·e_u + ∂_v v·e_v the divergence). A point
//                  whose neighbours cannot fix a quadratic keeps the kCorrectedSph weights.
// tools/study_surface_operators.cpp measures each on analytic surfaces (docs/validation.md
// "Surface operators").
#pragma once

#include <cstdint>
#include <vector>

#include "core/grid/grid.h"

namespace bubblesim::cpu {

enum class SurfaceOperator { kSph, kCorrectedSph, kLeastSquares };

template <int D>
class SurfaceSph {
 public:
  // `support` is the kernel's radius h; the weights are built once here (OpenMP), in an order
  // that does not depend on the thread count.
  SurfaceSph(const std::vector<Vec<D>>& position, const std::vector<Vec<D>>& normal, double support,
             SurfaceOperator kind);

  std::size_t size() const { return area_.size(); }
  // A_i = 1/δ_i with the number density δ_i = Σ_j W(|x̃_ij|) (j = i included), the quantity
  // the paper's redistribution evens out (appendix C eq. 4).
  const std::vector<double>& area() const { return area_; }
  const std::vector<double>& numberDensity() const { return density_; }
  // Mean number of neighbours within h, i itself excluded.
  double meanNeighbours() const;
  // Points that kept the corrected SPH weights (kLeastSquares only: too few neighbours).
  std::size_t fallbacks() const { return fallbacks_; }

  double support() const { return support_; }
  // f(j, x̃_ij) for every neighbour j of point i (i itself excluded), in a fixed order.
  template <typename F>
  void forEachNeighbour(std::size_t i, F&& f) const {
    for (std::uint32_t s = start_[i]; s < start_[i + 1]; ++s)
      f(static_cast<std::size_t>(neighbours_[s].j), neighbours_[s].offset);
  }

  std::vector<Vec<D>> gradient(const std::vector<double>& f) const;  // tangent at each x_i
  std::vector<double> divergence(const std::vector<Vec<D>>& v) const;
  std::vector<double> laplacian(const std::vector<double>& f) const;

 private:
  struct Neighbour {
    Neighbour() {}  // user-provided: resize() leaves the entries to buildNeighbours, unzeroed
    std::uint32_t j;
    Vec<D> offset;   // x̃_ij
    Vec<D> grad;     // g_ij
    double laplace;  // l_ij
  };
  void buildNeighbours(const std::vector<Vec<D>>& position, const std::vector<Vec<D>>& normal,
                       double support);
  void setSphWeights(double support);
  void correctGradient(std::size_t i, const Vec<D>& normal);
  bool setLeastSquaresWeights(std::size_t i, const Vec<D>& normal, double support);

  std::vector<std::uint32_t> start_;  // i -> first entry in neighbours_; size n + 1
  std::vector<Neighbour> neighbours_;
  std::vector<double> density_, area_;
  double support_ = 0.0;
  std::size_t fallbacks_ = 0;
};

}  // namespace bubblesim::cpu
