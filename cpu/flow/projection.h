// \brief The volumetric multiphase solve (docs/method.md §5 step 6): gravity on all faces, wall
// faces closed, face densities (1−θ)ρ_i + θρ_j across interfaces, the surface-tension jump
// k·γ·κ on interface faces (k = 2 between two gas regions) in ghost-fluid form, the same jump in
// the Poisson right-hand side and in the velocity update (balanced force: a bubble of constant
// curvature stays at rest), and volume control per region (Kim et al. 2007). The Poisson solve
// itself is the backend's (cpu::MgpcgSolverCpu or cuda::MgpcgSolverCuda): the stage runs on
// either, so it lives in namespace bubblesim.
#pragma once

#include <array>
#include <vector>

#include "core/flow/poisson_solver.h"
#include "core/scene/scene.h"
#include "core/sim/stage.h"

namespace bubblesim {

template <int D>
class Projection : public Stage<D> {
 public:
  Projection(const Scene& scene, PoissonSolver& solver);
  std::string name() const override { return "projection"; }
  bool changesRegionLevelSets() const override { return false; }
  TimeStepLimit limit(const SimState<D>& state) const override;
  void run(SimState<D>& state, double dt) override;

  std::map<std::string, double> diagnostics() const override {
    return {{"pressure_iterations", last_.iterations},
            {"pressure_residual", last_.relative_residual}};
  }
  // Carried between substeps: the volume-control integral and the pressure (the next solve's
  // initial guess, so a resumed run iterates exactly as an uninterrupted one).
  void saveState(std::vector<char>& out) const override;
  void loadState(const SimState<D>& state, const char*& p, const char* end) override;

  const std::vector<double>& pressure() const { return pressure_; }

 private:
  // The steps of run(), in order.
  void resizeWorkspace(const SimState<D>& state);
  void addGravityAndSetFaces(SimState<D>& state, double dt);
  std::vector<double> volumeControlTargets(const SimState<D>& state, double dt);
  void assembleRightHandSide(const SimState<D>& state, double dt,
                             const std::vector<double>& target);
  void solvePressure(const SimState<D>& state);
  void subtractPressureGradient(SimState<D>& state, double dt);

  const Scene& scene_;
  PoissonSolver& solver_;
  std::array<std::vector<float>, D> weight_;  // 1/ρ_f, 0 on closed faces
  std::array<std::vector<float>, D> jump_;    // p(high side) − p(low side) across the face
  std::vector<float> rhs_;
  std::vector<double> pressure_;               // kept as the next solve's initial guess
  std::vector<double> volume_error_integral_;  // ∫(V − V0)/V0 dt per region
  PoissonResult last_;
};

}  // namespace bubblesim
