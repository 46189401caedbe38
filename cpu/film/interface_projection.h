// \brief Where a film particle sits: on the interface between the two regions closest to it
// (the paper's appendix C.1 takes a particle to lie between its two closest regions). Near x the
// regions are those of χ_G in the 3^D cells around it; with φ_a ≤ φ_b the two smallest of their
// level sets (Catmull-Rom, cpu/tracking/level_set_sampling.h), the interface is the zero of
// ψ = (φ_a − φ_b)/2, which the overlap projection makes a distance there (φ_a = −φ_b).
#pragma once

#include "core/regions/interface_state.h"

namespace bubblesim::cpu {

template <int D>
struct ClosestInterface {
  bool found = false;                // two regions near x
  int a = -1, b = -1;                // φ_a(x) ≤ φ_b(x)
  double psi = 0.0;                  // (φ_a − φ_b)/2
  Vec<D> gradient = Vec<D>::Zero();  // ∇ψ, from a towards b
};

template <int D>
ClosestInterface<D> closestInterface(const InterfaceState<D>& interfaces, const Grid<D>& grid,
                                     const Vec<D>& x);

// Moves x onto ψ = 0 by Newton steps x ← x − ψ∇ψ/|∇ψ|² (the pair re-chosen at each), at most
// four, and sets `normal` to ∇ψ/|∇ψ| there. False, leaving x and normal as they were, where no
// two regions are near or the step does not settle within 0.01Δx.
template <int D>
bool projectOntoInterface(const InterfaceState<D>& interfaces, const Grid<D>& grid, Vec<D>& x,
                          Vec<D>& normal);

}  // namespace bubblesim::cpu
