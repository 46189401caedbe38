// \brief One emitted bubble (/emitters, docs/method.md "Sources"): where a draw puts it, whether
// it fits into one liquid there, and its insertion as a region of its own: a row in the region
// table, φ the exact distance to its sphere (circle in 2D), the liquid's φ carved around it, the
// rest volumes moved from the liquid to the bubble, and with the MLSLS tracker particles seeded
// on the new surface for both regions.
#pragma once

#include <cstdint>

#include "core/regions/topology_event.h"
#include "core/scene/scene.h"
#include "core/sim/sim_state.h"
#include "cpu/tracking/mlsls_tracker.h"

namespace bubblesim::cpu {

template <int D>
struct BubbleDraw {
  Vec<D> centre = Vec<D>::Zero();
  double radius = 0.0;
};

// Draw number `draw` of the emitter at /emitters/`index`: a centre uniform in its box and a
// radius uniform in [radius_min, radius_max], from (seed, index, draw) alone.
template <int D>
BubbleDraw<D> drawBubble(const EmitterSpec& emitter, std::uint64_t seed, int index,
                         std::uint64_t draw);

// The liquid region the bubble can form in: the region χ_G holds at every cell whose centre lies
// within radius + kEmitterClearanceCells·Δx (core/scene/scene.h) of the bubble's centre, when that
// region is a liquid and that ball lies inside the domain; -1 otherwise.
template <int D>
int liquidHost(const InterfaceState<D>& interfaces, const Grid<D>& grid,
               const BubbleDraw<D>& bubble);

// Inserts the bubble into `host` as a new region of `phase` (index `phase_index`) named
// "<emitter>.<n>" and returns the event (regions: the bubble, the host; volumes: the bubble's
// and what the host gave up). `particles`, when given, seeds MLSLS particles on the bubble's
// surface for the bubble and for the host (draw number `draw`), moved onto the exact sphere. The
// bubble's cells are marked in χ_G, for the next fit test; the rest of χ_G and φ_G are the
// caller's to rebuild (projectOverlapsAndRebuild), once for all the bubbles of a substep.
template <int D>
TopologyEvent insertBubble(SimState<D>& state, const EmitterSpec& emitter, int phase_index,
                           const Phase& phase, const BubbleDraw<D>& bubble, int host,
                           const MlslsSettings* particles, std::uint64_t draw);

}  // namespace bubblesim::cpu
