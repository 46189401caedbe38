// \brief Stage "viscosity" (docs/method.md §1, optional): per-region dynamic viscosity μ, implicit,
// variable coefficient. Runs after the velocity advection and before the projection, and is
// not built when every μ is 0 (it does nothing then).
//
// Equation: ρ ∂u/∂t = ∇·[μ(∇u + ∇uᵀ)], the variable-viscosity stress tensor of Kang, Fedkiw &
// Liu, "A boundary condition capturing method for multiphase incompressible flow", J. Sci.
// Comput. 15(3), 2000 (the same form as Popinet's Basilisk solver, src/viscosity.h).
// Time splitting, per component a on its MAC faces:
//
//   ρ_f (u_a' − u_a)/Δt = ∇·(μ ∇u_a')  +  ∇·(μ ∂u/∂x_a)
//                         implicit       explicit, from the pre-step velocity u
//
// Backward Euler on ∇·(μ∇u_a) is unconditionally stable. The transpose part is
// ∂_a(μ ∇·u) + (∇μ)·(∂u/∂x_a): it vanishes where μ is constant and u is solenoidal, and treating
// it explicitly decouples the components into D symmetric positive definite systems (Basilisk
// treats the full tensor implicitly, with a relaxation that couples the components). The input
// here is the advected, not yet projected velocity: on its gradient part, where μ is constant,
// the transpose part equals the implicit one, so those modes get (1 − λΔt)/(1 + λΔt), bounded
// by 1 but not damped at large Δt; the projection that follows removes them.
//
// Space (standard MAC): the flux of ∂_a u_a sits at cell centres, where μ is the cell's own
// value; the flux of ∂_b u_a (b ≠ a) sits on the cell edge (a corner in 2D) shared by the faces
// f and f + e_b, where μ is the harmonic mean of the four cells around the edge. Harmonic,
// because shear stress crossing a layered interface is continuous: the layers act as
// resistances in series, and the harmonic mean gives the exact flux of a planar interface on a
// cell boundary (Patankar, Numerical Heat Transfer and Fluid Flow, 1980, §4.2-3). An arithmetic
// mean lets a ratio-100 jump pass ~50 times the thin fluid's shear across the edge (10% off in
// the two-layer Poiseuille test of tests/unit/test_viscosity.cpp, 0.4% harmonic). With
// μ = 0 in one of the cells (an inviscid gas) no shear crosses: that side is stress free.
// ρ_f is faceDensities() of the substep (core/regions/face_density.h, built once per substep).
//
// Boundaries, per side: wall_no_slip: tangential ghost = −interior (u = 0 on the wall);
// wall_free_slip: ghost = interior (no shear stress); open: ghost = interior (zero normal
// gradient). Wall-normal faces are 0 in every stencil and are not unknowns (left untouched);
// boundary faces of open sides are unknowns.
//
// The step is a plain-data problem (core/flow/viscosity_solver.h): this stage gives μ per cell
// and ρ_f per face, the backend's solver (cpu::ViscositySolverCpu, or cuda::ViscositySolverCuda
// on the CUDA backend) assembles and solves, by Jacobi-preconditioned CG in double warm-started
// from the current velocity, to the relative residual ||b − Ax||₂/||b||₂ ≤
// method.pressure_tolerance in at most method.pressure_max_iterations iterations; otherwise
// NumericalError with the frame, stage, component and residual.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "core/flow/viscosity_solver.h"
#include "core/scene/scene.h"
#include "core/sim/stage.h"

namespace bubblesim {

template <int D>
class Viscosity : public Stage<D> {
 public:
  // The solver is the backend's; it outlives the stage.
  Viscosity(const Scene& scene, ViscositySolver& solver);
  std::string name() const override { return "viscosity"; }
  bool changesRegionLevelSets() const override { return false; }
  void run(SimState<D>& state, double dt) override;

  std::map<std::string, double> diagnostics() const override {
    return {{"iterations", static_cast<double>(iterations_)}, {"residual", residual_}};
  }

 private:
  const Scene& scene_;
  ViscositySolver* solver_;
  ViscosityProblem problem_;  // boundary flags; the arrays below, per run
  std::vector<double> cell_viscosity_;

  int iterations_ = 0;   // max over the components of the last run
  double residual_ = 0;  // max relative residual of the last run
};

}  // namespace bubblesim
