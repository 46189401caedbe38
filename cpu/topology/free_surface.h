// \brief Bubbles at the free surface (docs/method.md §4 step 4, burst): a gas region is under
// the free surface where a liquid film of at most one cell separates it from the gas ambient
// (or it touches the ambient directly). Until thin films are simulated, the scene says how long
// such a cap film lasts (/method/topology/burst_after).
#pragma once

#include <vector>

#include "core/regions/interface_state.h"

namespace bubblesim::cpu {

// Per region id: 1 for an active gas region under the free surface, else 0 (all 0 when the
// ambient is not gas).
template <int D>
std::vector<char> underTheFreeSurface(const InterfaceState<D>& interfaces);

}  // namespace bubblesim::cpu
