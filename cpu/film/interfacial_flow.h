// \brief Stage `interfacial_flow` (docs/method.md §6; the paper's appendix C): the film particles
// L on the interfaces. Seeded at the start (cpu/film/film_seeding.h); each substep they move
// with u_G (SSP-RK3, as the MLSLS particles), are projected back onto the interface between
// their two closest regions (cpu/film/interface_projection.h), and their area, thickness and
// concentration are updated. So far the film is carried, not solved: its tangential flow
// (Marangoni, drainage: appendix C.2) and rupture are not in the code, so each particle keeps
// its volume and surfactant; a particle that finds no interface (its region gone) is removed
// and its volume and surfactant are reported as lost.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "core/scene/scene.h"
#include "core/sim/stage.h"

namespace bubblesim::cpu {

template <int D>
class InterfacialFlow : public Stage<D> {
 public:
  explicit InterfacialFlow(const Scene& scene);
  std::string name() const override { return "interfacial_flow"; }
  bool changesRegionLevelSets() const override { return false; }
  void initialize(SimState<D>& state) override;
  void run(SimState<D>& state, double dt) override;
  std::map<std::string, double> diagnostics() const override { return diagnostics_; }
  void saveState(std::vector<char>& out) const override;
  void loadState(const SimState<D>& state, const char*& p, const char* end) override;

 private:
  InterfacialFlowSpec spec_;
  std::uint64_t seed_;
  double lost_volume_ = 0.0, lost_surfactant_ = 0.0;  // since the start
  std::map<std::string, double> diagnostics_;
  void summarise(const SimState<D>& state);
};

}  // namespace bubblesim::cpu
