#include "core/regions/topology_event.h"

namespace bubblesim {

const char* toString(TopologyKind kind) {
  switch (kind) {
    case TopologyKind::kSplit:
      return "split";
    case TopologyKind::kMerge:
      return "merge";
    case TopologyKind::kRemove:
      return "remove";
    case TopologyKind::kEmit:
      return "emit";
  }
  return "?";
}

}  // namespace bubblesim
