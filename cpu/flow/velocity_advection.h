// \brief Stage "advect_velocity" (docs/method.md §5 step 5): u_G advected by itself with the
// scene's scheme on the chosen backend (cpu::advectVelocity or cuda::advectVelocity); MacCormack is
// first-order within one cell of a density jump.
#pragma once

#include <functional>
#include <vector>

#include "core/flow/flow_views.h"
#include "core/regions/interface_state.h"
#include "core/sim/stage.h"

namespace bubblesim {

using AdvectVelocityFn = std::function<void(const ConstMacView&, const MacView&, double,
                                            AdvectionScheme, const unsigned char*)>;

// One byte per cell: 1 where the cell or one of its 3^D − 1 neighbours holds a region of another
// density (the cells whose faces MacCormack advects first-order, see macCormackFaceValue in
// core/flow/advection_kernels.h); empty when the interfaces hold no density jump.
template <int D>
std::vector<unsigned char> densityJumpCells(const InterfaceState<D>& interfaces);

template <int D>
class VelocityAdvection : public Stage<D> {
 public:
  VelocityAdvection(AdvectionScheme scheme, AdvectVelocityFn advect)
      : scheme_(scheme), advect_(std::move(advect)) {}
  std::string name() const override { return "advect_velocity"; }
  bool changesRegionLevelSets() const override { return false; }
  void run(SimState<D>& state, double dt) override;

 private:
  AdvectionScheme scheme_;
  AdvectVelocityFn advect_;
  MacField<D> scratch_;
};

}  // namespace bubblesim
