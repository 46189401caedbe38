// \brief Stage `interfacial_flow` (docs/method.md §6; the paper's appendix C): the film particles
// L on the interfaces. Seeded at the start (cpu/film/film_seeding.h). Each substep they move
// with the normal part of u_G and their own tangential velocity u⊤, are projected back onto the
// interface between their two closest regions (cpu/film/interface_projection.h), their area,
// thickness and concentration are updated, and u⊤ is accelerated by the Marangoni stress and
// gravity (cpu/film/film_flow.h). Each particle keeps its volume and surfactant (no rupture or
// transfer yet); a particle that finds no interface (its region gone) is removed, and its volume
// and surfactant are reported as lost.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/scene/scene.h"
#include "core/sim/stage.h"
#include "cpu/film/film_flow.h"

namespace bubblesim::cpu {

template <int D>
class InterfacialFlow : public Stage<D> {
 public:
  explicit InterfacialFlow(const Scene& scene);
  std::string name() const override { return "interfacial_flow"; }
  bool changesRegionLevelSets() const override { return false; }
  TimeStepLimit limit(const SimState<D>& state) const override;
  void initialize(SimState<D>& state) override;
  void run(SimState<D>& state, double dt) override;
  std::map<std::string, double> diagnostics() const override { return diagnostics_; }
  void saveState(std::vector<char>& out) const override;
  void loadState(const SimState<D>& state, const char*& p, const char* end) override;

 private:
  double spacing(const SimState<D>& state) const { return spec_.spacing * state.grid.dx(); }

  InterfacialFlowSpec spec_;
  FilmFlowConstants<D> constants_;
  std::unique_ptr<SurfaceSph<D>> operators_;  // of the film as the last substep left it
  std::uint64_t seed_;
  double lost_volume_ = 0.0, lost_surfactant_ = 0.0;  // since the start
  std::map<std::string, double> diagnostics_;
  void summarise(const SimState<D>& state);
};

}  // namespace bubblesim::cpu
