// \brief Stage "liquid_sources" (/sources, docs/method.md "Sources: liquid sources"), first in
// the substep: while a source pours, its nozzle (cpu/sources/nozzle.h) is made part of the
// liquid it feeds (its region, or the piece of that liquid at the nozzle: a jet the split made a
// region of its own) (φ the union with the nozzle's cylinder, the other regions carved away), and
// the region's rest volume grows by what comes in: the nozzle's content in the first substep, then
// in each substep whose interfaces move with a velocity a pouring projection left (the
// projection prescribes the nozzle's faces), what the patch lets in, Σ speed · face area · Δt. With
// the MLSLS tracker the particles on the nozzle's wall are seeded anew on the exact cylinder (and
// on its cap in the first substep), for the liquid and the region outside it. Running first, the
// tracker's stages of the same substep rebuild χ_G, φ_G and the particles' fits with the nozzle in
// place.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/scene/scene.h"
#include "core/sim/stage.h"
#include "cpu/sources/nozzle.h"
#include "cpu/tracking/mlsls_tracker.h"

namespace bubblesim::cpu {

template <int D>
class LiquidSources : public Stage<D> {
 public:
  // `particles`: the MLSLS tracker's settings, to seed the nozzle's wall; none with levelset.
  LiquidSources(const Scene& scene, std::optional<MlslsSettings> particles);
  std::string name() const override { return "liquid_sources"; }
  void run(SimState<D>& state, double dt) override;
  // The volume each source has added since the start ("volume_added.<name>") and in all.
  std::map<std::string, double> diagnostics() const override { return diagnostics_; }
  void saveState(std::vector<char>& out) const override;
  void loadState(const SimState<D>& state, const char*& p, const char* end) override;

 private:
  // Returns the volume the fill added to the liquid.
  double fillNozzle(InterfaceState<D>& in, const Grid<D>& grid, const Nozzle<D>& nozzle,
                    int region) const;
  void seedNozzleWall(SimState<D>& state, const Nozzle<D>& nozzle, int region, bool with_cap,
                      std::uint64_t draw) const;

  std::vector<SourceSpec> sources_;
  std::optional<MlslsSettings> particles_;
  std::vector<double> added_;          // m³ (m² in 2D) per source
  std::vector<std::int64_t> started_;  // 1 once a source has poured
  std::vector<std::int64_t> pouring_;  // 1 where it poured in the last substep
  std::vector<int> fed_;               // the region each fed this substep
  std::map<std::string, double> diagnostics_;
};

}  // namespace bubblesim::cpu
