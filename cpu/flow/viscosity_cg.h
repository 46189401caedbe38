// \brief The implicit viscous step's solver on the CPU (core/flow/viscosity_solver.h), OpenMP:
// assembly by core/flow/viscosity_kernels.h, then Jacobi-preconditioned CG in double per
// component, warm-started from the pre-step velocity. Sums are taken in a fixed order (lattice
// rows, then the rows in sequence): bitwise the same result for any thread count. Working
// memory: (5 + D) doubles per face of one component, and a copy of the pre-step velocity.
// CUDA twin: cuda/viscosity_cg.h.
#pragma once

#include <vector>

#include "core/flow/viscosity_solver.h"

namespace bubblesim::cpu {

// Kernel-level operations, the twins of the bubblesim::cuda functions of the same name.
// The system of component `axis` from the pre-step velocity u.
void assembleViscousSystem(const ViscosityProblem& problem, const ConstMacView& u, int axis,
                           double dt, ViscousSystem& system);
// ax = A x for an assembled system (x and ax: one value per face of its component).
void applyViscousOperator(const ViscosityProblem& problem, const ViscousSystem& system,
                          const double* x, double* ax);

class ViscositySolverCpu : public ViscositySolver {
 public:
  ViscosityResult solve(const ViscosityProblem& problem, const MacView& velocity, double dt,
                        const ViscositySettings& settings) override;

 private:
  ViscosityComponentResult solveComponent(const ViscosityProblem& problem,
                                          const ViscositySettings& settings);

  std::vector<float> pre_step_[3];  // u before the step (the explicit part reads it)
  ViscousSystem system_;
  std::vector<double> residual_, direction_, product_, row_sums_;
};

}  // namespace bubblesim::cpu
