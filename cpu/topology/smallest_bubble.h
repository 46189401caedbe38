// \brief The scripted "merge the smallest bubble" event (docs/scene-format.md, events; the paper's
// merging-bubbles scene merges the smallest bubble with a neighbour every 10 frames): which
// bubble is smallest, and which bubble it touches most.
#pragma once

#include <utility>

#include "core/regions/interface_state.h"

namespace bubblesim::cpu {

// {smallest, neighbour} among the active gas regions other than the ambient: the one of least
// volume (one-cell Heaviside ramp; ties to the lower id), and the one sharing the most cell faces
// with it in χ_G, counting a face across a one-cell film of another region too (ties to the
// lower id). {-1, -1} when the smallest touches no other bubble or there is no smallest.
template <int D>
std::pair<int, int> smallestBubbleAndNeighbour(const InterfaceState<D>& interfaces);

}  // namespace bubblesim::cpu
