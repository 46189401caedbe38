// \brief The SPH kernel of the interfacial flow (docs/method.md "Interfacial flow"): Wendland's
// C2 function of the manifold's dimension m = D − 1 (a curve in 2D, a surface in 3D) with support
// radius h, so W(r) = 0 for r ≥ h and ∫ W = 1 over the tangent line or plane.
//   m = 1: W = 5/(4h) (1 − q)³ (1 + 3q),       m = 2: W = 7/(πh²) (1 − q)⁴ (1 + 4q),   q = r/h.
#pragma once

#include "core/grid/math_constants.h"

namespace bubblesim::cpu {

// The film's support h in particle spacings: at 3 the kernel's sum over an even row of particles
// answers a stretch 1.6% too weakly (a Marangoni wave 0.8% slow); at 4, 0.1% (docs/validation.md
// "Film flow").
inline constexpr double kFilmSupportSpacings = 4.0;

template <int M>
struct WendlandC2 {
  static_assert(M == 1 || M == 2, "a film is a curve or a surface");

  double h;

  double value(double r) const {
    const double q = r / h;
    if (q >= 1.0) return 0.0;
    const double s = 1.0 - q;
    if constexpr (M == 1)
      return 5.0 / (4.0 * h) * s * s * s * (1.0 + 3.0 * q);
    else
      return 7.0 / (kPi * h * h) * s * s * s * s * (1.0 + 4.0 * q);
  }
  // dW/dr (≤ 0).
  double slope(double r) const {
    const double q = r / h;
    if (q >= 1.0) return 0.0;
    const double s = 1.0 - q;
    if constexpr (M == 1)
      return -15.0 / (h * h) * q * s * s;
    else
      return -140.0 / (kPi * h * h * h) * q * s * s * s;
  }
};

}  // namespace bubblesim::cpu
