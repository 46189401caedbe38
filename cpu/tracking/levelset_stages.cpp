// \brief The redistance and curvature stages of the standard level-set tracker.
#include "cpu/tracking/levelset_tracker.h"

namespace bubblesim::cpu {

template <int D>
void LevelSetRedistance<D>::run(SimState<D>& state, double) {
  for (RegionalLevelSet<D>& phi : state.interfaces.phi) redistance(phi, state.grid);
  projectOverlapsAndRebuild(state.interfaces);
}

template <int D>
void LevelSetCurvature<D>::run(SimState<D>& state, double) {
  computeInterfaceCurvature(state, scheme_);
}

template class LevelSetRedistance<2>;
template class LevelSetRedistance<3>;
template class LevelSetCurvature<2>;
template class LevelSetCurvature<3>;

}  // namespace bubblesim::cpu
