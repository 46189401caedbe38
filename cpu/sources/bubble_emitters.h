// \brief Stage "emit_bubbles" (/emitters, docs/method.md "Sources"), after the topology stage:
// each emitter's bubble k is due at start + k / rate (before stop). At the end of a substep
// every due bubble is drawn (cpu/sources/bubble_insertion.h) and inserted where it fits into
// one liquid; a draw that does not fit is drawn again, up to kDrawsPerBubble times, after which
// the bubble waits for the next substep (the emitter stays behind its schedule while its box
// is crowded, and catches up once there is room). Each bubble is an "emit" event. The draws
// depend on the seed, the emitter and a count alone: runs reproduce for any thread count and
// after a resume.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/scene/scene.h"
#include "core/sim/stage.h"
#include "cpu/tracking/mlsls_tracker.h"

namespace bubblesim::cpu {

constexpr int kDrawsPerBubble = 16;

template <int D>
class BubbleEmitters : public Stage<D> {
 public:
  // `particles`: the MLSLS tracker's settings, to seed the new surfaces; none with levelset.
  BubbleEmitters(const Scene& scene, std::optional<MlslsSettings> particles);
  std::string name() const override { return "emit_bubbles"; }
  bool recordsRegionChanges() const override { return true; }  // each bubble an event
  void run(SimState<D>& state, double dt) override;
  std::map<std::string, double> diagnostics() const override { return diagnostics_; }
  // How many bubbles and draws each emitter has made.
  void saveState(std::vector<char>& out) const override;
  void loadState(const SimState<D>& state, const char*& p, const char* end) override;

 private:
  // When emitter i's next bubble is due: start + k / rate for its k-th.
  double nextDue(std::size_t i) const;
  // Emits what emitter i owes by `time`; returns the bubbles made.
  int emitDue(SimState<D>& state, std::size_t i, double time);

  std::vector<EmitterSpec> emitters_;
  std::vector<Phase> phases_;
  std::uint64_t seed_ = 0;
  std::optional<MlslsSettings> particles_;
  std::vector<std::int64_t> emitted_, draws_;
  std::map<std::string, double> diagnostics_;
};

}  // namespace bubblesim::cpu
