// \brief Exact signed distance from a point to an axis-aligned, centred ellipse (D = 2) or
// ellipsoid (D = 3) with semi-axes e: negative inside.
#pragma once

#include "core/grid/grid.h"

namespace bubblesim {

// `y` is in the ellipsoid's own frame (its centre at 0, its axes along the coordinates).
template <int D>
double ellipsoidSignedDistance(const Vec<D>& semi_axes, const Vec<D>& y);

}  // namespace bubblesim
