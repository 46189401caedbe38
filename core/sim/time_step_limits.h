// \brief Substep limits shared by the stages: the advective CFL (particle motion below r_N/2,
// docs/method.md §4) and the explicit capillary limit of Brackbill et al. 1992 (docs/references.md
// §6), with k = 2 on gas-gas interfaces (a film has two surfaces, docs/method.md §1), and the
// explicit film flow's (docs/method.md §6).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/grid/mac_field.h"
#include "core/sim/stage.h"

namespace bubblesim {

struct Scene;
class RegionTable;

// dt <= cfl·dx / max|u|; unlimited for a fluid at rest.
TimeStepLimit advectiveLimit(double cfl, double dx, double max_speed);

// An upper bound of max|u| over the domain from the faces: sqrt(Σ_a max|u_a|²). The largest
// component alone lets a diagonal flow move √D·cfl cells per substep — 2.8 cells at cfl = 2 in
// 2D, past the r_N/2 = 2 cells particles may travel (docs/method.md §4).
template <int D>
double speedBound(const MacField<D>& u) {
  double sum = 0.0;
  for (int a = 0; a < D; ++a) {
    double m = 0.0;
    for (float v : u.component(a)) m = std::max(m, static_cast<double>(std::abs(v)));
    sum += m * m;
  }
  return std::sqrt(sum);
}

// dt <= sqrt((ρ_a + ρ_b) dx³ / (4π k γ)) over the pairs of regions that can share an interface;
// unlimited when γ = 0 or the scene has one region.
TimeStepLimit capillaryLimit(const RegionTable& table, double surface_tension, double dx);

// The scene's regions and, for each emitter, two of its bubbles (a film between two of them is
// a pair of its own): every pair of phases the run can bring into contact.
RegionTable regionsOfTheRun(const Scene& scene);

// The explicit film flow's limit (cpu/film/film_flow.h): half a spacing s for its fastest
// signal, the Marangoni wave sqrt(2R̄TΓ/(ρη)) plus the particle's speed, and at most
// sqrt(0.1 s/|g|) under gravity. filmSignalLimit is the first, filmGravityLimit the second.
inline double filmWaveSpeed(double rt, double concentration, double density, double thickness) {
  return std::sqrt(2.0 * rt * std::max(concentration, 0.0) / (density * thickness));
}
inline double filmSignalLimit(double spacing, double speed) {
  return speed > 0.0 ? 0.5 * spacing / speed : std::numeric_limits<double>::infinity();
}
inline double filmGravityLimit(double spacing, double gravity) {
  return gravity > 0.0 ? std::sqrt(0.1 * spacing / gravity)
                       : std::numeric_limits<double>::infinity();
}
// The film's limit at the start, at η₀ and Γ₀ and at rest; unlimited without /interfacial_flow.
TimeStepLimit filmStartLimit(const Scene& scene);

// Before a run: a scene whose capillary limit or film limit alone needs more than
// /time/max_substeps substeps per frame cannot finish its first frame. Throws SceneError at
// /time/max_substeps naming the limit, the substeps needed and what to change.
void requireFeasibleSubsteps(const Scene& scene);

}  // namespace bubblesim
