// \brief Curvature of a region's zero level set from height functions (issue #18): near a point
// x of the interface, the heights of the zero set along the axis m closest to the normal, in the
// 3 (2D) or 3×3 (3D) columns around x, each the zero crossing of φ nearest x (the cubic through
// four values along the column), give κ by central differences of h (Cummins, Francois & Kothe
// 2005, with the heights of the zero set instead of volume-fraction sums). κ then depends on the
// zero set (to the cubic's O(Δx⁴)):
// ∇·(∇φ/|∇φ|) depends on φ off it too, and a redistanced φ whose band is not a distance can hold
// a non-round drop at rest (a spurious equilibrium).
#pragma once

#include <optional>

#include "core/grid/grid.h"
#include "core/regions/regional_level_set.h"

namespace bubblesim::cpu {

// The sum of principal curvatures of {φ = 0} near x, positive where the region (φ < 0) is
// convex; none when a column has no crossing within four cells of x (a feature too thin or
// too curved for heights).
template <int D>
std::optional<double> heightFunctionCurvature(const RegionalLevelSet<D>& phi, const Grid<D>& grid,
                                              const Vec<D>& x);

}  // namespace bubblesim::cpu
