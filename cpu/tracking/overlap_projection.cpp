// \brief Losasso et al. 2006 overlap/vacuum projection (docs/method.md §4 step 2): where the two
// smallest regional level sets φ_i < φ_j disagree with a partition, subtract 0.5(φ_i + φ_j) from
// every level set but those clamped at +band there (far outside); then χ_G = argmin φ_i and
// φ_G = min φ_i (negative everywhere).
#include <cmath>
#include <limits>
#include <vector>

#include "cpu/tracking/levelset_tracker.h"
#include "cpu/tracking/region_parallel.h"

namespace bubblesim::cpu {

template <int D>
void projectOverlapsAndRebuild(InterfaceState<D>& interfaces) {
  const Grid<D>& grid = interfaces.chi.grid();
  const std::size_t cells = grid.cellCount();
  const float band = interfaces.band;
  std::vector<float> smallest(cells, band), second(cells, band);
  std::vector<std::int32_t> owner(cells, 0);
  for (std::size_t id = 0; id < interfaces.phi.size(); ++id) {
    const RegionalLevelSet<D>& phi = interfaces.phi[id];
    const std::ptrdiff_t count = static_cast<std::ptrdiff_t>(phi.storedCells());
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t s = 0; s < count; ++s) {
      const std::size_t cell = grid.cellLinear(phi.cellAt(static_cast<std::size_t>(s)));
      const float v = phi.data()[s];
      if (v < smallest[cell]) {
        second[cell] = smallest[cell];
        smallest[cell] = v;
        owner[cell] = static_cast<std::int32_t>(id);
      } else if (v < second[cell]) {
        second[cell] = v;
      }
    }
  }
  forEachRegion(
      interfaces.phi.size(), [&](std::size_t id) { return interfaces.phi[id].storedCells(); },
      [&](std::size_t id) {
        RegionalLevelSet<D>& phi = interfaces.phi[id];
        const std::ptrdiff_t count = static_cast<std::ptrdiff_t>(phi.storedCells());
#pragma omp parallel for schedule(static)
        for (std::ptrdiff_t s = 0; s < count; ++s) {
          const std::size_t cell = grid.cellLinear(phi.cellAt(static_cast<std::size_t>(s)));
          // A value clamped at +band says "at least a band away": a shift would bring a far
          // region into the band of a vacuum it does not border, and its box grows to follow.
          if (phi.data()[s] >= band) continue;
          const float shift = 0.5f * (smallest[cell] + second[cell]);
          phi.setStored(static_cast<std::size_t>(s), phi.data()[s] - shift);
        }
      });
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t s = 0; s < static_cast<std::ptrdiff_t>(cells); ++s) {
    interfaces.chi[static_cast<std::size_t>(s)] = owner[s];
    interfaces.phi_global[static_cast<std::size_t>(s)] =
        std::min(0.0f, 0.5f * (smallest[s] - second[s]));
  }
}

template void projectOverlapsAndRebuild<2>(InterfaceState<2>&);
template void projectOverlapsAndRebuild<3>(InterfaceState<3>&);

}  // namespace bubblesim::cpu
