// \brief A change of the region table (docs/method.md §4 step 4, the paper's §4 topology step): a
// region split into its connected pieces, two regions merged into one, an unresolved fragment
// removed, or a bubble emitted into a liquid (cpu/sources/bubble_emitters.h). The topology stage
// records each; the run report lists a frame's events.
#pragma once

#include <string>
#include <vector>

namespace bubblesim {

enum class TopologyKind { kSplit, kMerge, kRemove, kEmit };

const char* toString(TopologyKind kind);

struct TopologyEvent {
  TopologyKind kind = TopologyKind::kSplit;
  double time = 0.0;  // simulated time at the end of the substep that made the change
  // split: the parent, then the regions made from its other pieces; merge: the region kept,
  // then the one absorbed; remove: the region that lost the fragment; emit: the new bubble, then
  // the liquid region it formed in.
  std::vector<int> regions;
  // The volume (area in 2D) of each of `regions` just before the event, by the one-cell
  // Heaviside ramp (split: of the pieces; remove: the fragment's, what the region lost; emit:
  // the bubble's, and what the liquid gave up for it).
  std::vector<double> volumes;
  std::string reason;  // "pinched off", "liquids in contact", "/events/0", ...
};

}  // namespace bubblesim
