// \brief Signed distance (negative inside) to a sphere carrying one shape mode: the polar curve
// r(θ) = R(1 + ε cos nθ) in 2D, the surface of revolution r(θ) = R(1 + ε P_n(cos θ)) in 3D,
// θ the angle from a unit axis. The initial shape of oscillating-drop tests (Lamb §275).
#pragma once

#include "core/grid/grid.h"

namespace bubblesim {

struct ShapeMode {
  double radius = 0.0;     // R
  int n = 2;               // the mode number
  double amplitude = 0.0;  // ε, |ε| < 1
};

// The Legendre polynomial P_n(x), by Bonnet's recursion.
double legendre(int n, double x);

// The mode's radius at angle θ from the axis.
template <int D>
double modeRadius(const ShapeMode& mode, double theta);

// `y` relative to the centre, `axis` a unit vector. Exact to rounding: see the .cpp.
template <int D>
double modeShapeSignedDistance(const ShapeMode& mode, const Vec<D>& axis, const Vec<D>& y);

}  // namespace bubblesim
