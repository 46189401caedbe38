#include "cpu/sources/bubble_emitters.h"

#include <algorithm>
#include <cmath>

#include "core/sim/state_bytes.h"
#include "cpu/sources/bubble_insertion.h"
#include "cpu/tracking/levelset_tracker.h"

namespace bubblesim::cpu {

template <int D>
BubbleEmitters<D>::BubbleEmitters(const Scene& scene, std::optional<MlslsSettings> particles)
    : emitters_(scene.emitters),
      phases_(scene.phases),
      seed_(scene.seed),
      particles_(particles),
      emitted_(scene.emitters.size(), 0),
      draws_(scene.emitters.size(), 0) {}

template <int D>
double BubbleEmitters<D>::nextDue(std::size_t i) const {
  return emitters_[i].start + static_cast<double>(emitted_[i]) / emitters_[i].rate;
}

template <int D>
int BubbleEmitters<D>::emitDue(SimState<D>& state, std::size_t i, double time) {
  const EmitterSpec& e = emitters_[i];
  int made = 0;
  while (true) {
    const double due = nextDue(i);
    if (due > time || due >= e.stop) return made;
    int host = -1;
    BubbleDraw<D> bubble;
    for (int attempt = 0; attempt < kDrawsPerBubble && host < 0; ++attempt) {
      bubble =
          drawBubble<D>(e, seed_, static_cast<int>(i), static_cast<std::uint64_t>(draws_[i]++));
      host = liquidHost(state.interfaces, state.grid, bubble);
    }
    if (host < 0) return made;  // no room now: the bubble waits
    // Seeding draws apart from grid_to_particle's (substep + 1).
    const std::uint64_t draw = (static_cast<std::uint64_t>(state.substep) + 1) | (1ull << 63);
    TopologyEvent event =
        insertBubble(state, e, e.phase, phases_[static_cast<std::size_t>(e.phase)], bubble, host,
                     particles_ ? &*particles_ : nullptr, draw);
    state.topology_events.push_back(std::move(event));
    ++emitted_[i];
    ++made;
  }
}

template <int D>
void BubbleEmitters<D>::run(SimState<D>& state, double dt) {
  const std::size_t events = state.topology_events.size();
  int made = 0, waiting = 0;
  // A bubble due at the end of the substep is due in it, whatever the rounding of time + dt
  // (late in a long run of short substeps the rounding of t outgrows 1e-9 dt).
  const double t = state.time + dt;
  const double end = t + std::max(1e-9 * dt, 4 * (std::nextafter(t, 2 * t + 1) - t));
  for (std::size_t i = 0; i < emitters_.size(); ++i) {
    made += emitDue(state, i, end);
    if (nextDue(i) <= end && nextDue(i) < emitters_[i].stop) ++waiting;
  }
  for (std::size_t k = events; k < state.topology_events.size(); ++k)
    state.topology_events[k].time = state.time + dt;
  if (made > 0) {
    projectOverlapsAndRebuild(state.interfaces);
    // What the tracker and the flow cached for this substep describes the old regions.
    state.particle_curvature_substep = -1;
    state.face_density_substep = -1;
  }
  diagnostics_ = {{"bubbles", static_cast<double>(made)},
                  {"emitters_waiting", static_cast<double>(waiting)}};
}

template <int D>
void BubbleEmitters<D>::saveState(std::vector<char>& out) const {
  state_bytes::putVector(out, emitted_);
  state_bytes::putVector(out, draws_);
}

template <int D>
void BubbleEmitters<D>::loadState(const SimState<D>&, const char*& p, const char* end) {
  std::vector<std::int64_t> emitted, draws;
  state_bytes::getVector(p, end, emitted);
  state_bytes::getVector(p, end, draws);
  if (emitted.size() != emitters_.size() || draws.size() != emitters_.size())
    throw StateFormatError("emit_bubbles: saved for another number of /emitters");
  emitted_ = std::move(emitted);
  draws_ = std::move(draws);
}

template class BubbleEmitters<2>;
template class BubbleEmitters<3>;

}  // namespace bubblesim::cpu
