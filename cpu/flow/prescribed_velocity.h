// \brief Stage "prescribed_velocity" for kinematic scenes (`velocity.prescribed`, e.g. the vortex
// in a box of docs/references.md §2): every substep u_G is set from the scene's expressions at the
// substep's midpoint time t + dt/2, so the trackers' midpoint (RK2) backtrace stays second order
// in time, and the volumetric solve is not built. fillVelocity also sets `velocity.initial` at t=0.
#pragma once

#include <map>
#include <vector>

#include "core/scene/velocity_expression.h"
#include "core/sim/stage.h"

namespace bubblesim::cpu {

// Evaluates the field on the OpenMP threads, one VelocityEvaluator per thread (muparser parsers
// are not shareable): component a at the centre of every face normal to axis a.
class FaceSampler {
 public:
  FaceSampler(const VelocityFieldSpec& field, int dimension);
  bool dependsOnTime() const { return evaluators_.front().dependsOnTime(); }
  // Sets every face of `velocity` to u(x_face, t); returns the speed bound sqrt(Σ_a max|u_a|²)
  // (core/sim/time_step_limits.h). Throws
  // SceneError at the expression's pointer, naming the point, where the field is not finite.
  template <int D>
  double fill(double t, MacField<D>& velocity);
  // The speed bound over the faces of `grid` at time t, nothing stored.
  template <int D>
  double speedBound(const Grid<D>& grid, double t);

 private:
  template <int D>
  double sample(const Grid<D>& grid, double t, MacField<D>* out);

  VelocityFieldSpec field_;
  std::vector<VelocityEvaluator> evaluators_;  // [thread]
};

// u_G <- the field at time t (the initial velocity of a dynamic scene).
template <int D>
void fillVelocity(const VelocityFieldSpec& field, double t, MacField<D>& velocity);

// The substep obeys the advective CFL at its midpoint, where the field is sampled:
// dt · max|u_a(t + dt/2)| <= cfl·dx. At the end of run() the next substep is planned: its dt
// predicted from the last midpoints (a growing maximum extrapolated) and checked by sampling the
// field at its midpoint; limit() returns that dt (shortening it and sampling again if the check
// failed) and the next run() uses the sample. So a substep costs about one sampling, timed in
// run(); limit() samples only before the first substep or when a check fails.
template <int D>
class PrescribedVelocity : public Stage<D> {
 public:
  // `frame_seconds` = 1 / fps: substeps end on frame ends, as Simulation<D> cuts them.
  PrescribedVelocity(const VelocityFieldSpec& field, double cfl, double frame_seconds)
      : sampler_(field, D), cfl_(cfl), frame_seconds_(frame_seconds) {}
  std::string name() const override { return "prescribed_velocity"; }
  bool changesRegionLevelSets() const override { return false; }
  TimeStepLimit limit(const SimState<D>& state) const override;  // "cfl"
  void run(SimState<D>& state, double dt) override;
  // Of the last substep: "cells_per_substep", |u|_bound·dt/dx (the CFL number it had), and
  // "samplings", how often the field was sampled for it.
  std::map<std::string, double> diagnostics() const override {
    return {{"cells_per_substep", cells_per_substep_}, {"samplings", samplings_reported_}};
  }
  // Checkpoints: the planned substep (its sample included) and the last midpoints, so a resumed
  // run predicts and samples its substeps exactly as an uninterrupted one.
  void saveState(std::vector<char>& out) const override;
  void loadState(const SimState<D>& state, const char*& p, const char* end) override;

 private:
  double sampleSteady(const Grid<D>& grid) const;  // returns the speed bound
  // The dt a substep from `start` may take: predicted, capped by the CFL of u_G's speed bound
  // `u_max` (the simulation's own limit) and by the frame's end.
  double predictStep(double start, int frame, double u_max, double dx) const;
  // Samples the field at start + dt/2 into checked_.
  void check(const Grid<D>& grid, double start, double dt) const;

  mutable FaceSampler sampler_;  // evaluating writes the parsers' variables
  double cfl_;
  double frame_seconds_;
  // A field without t is sampled once.
  mutable MacField<D> steady_;
  mutable double steady_max_ = -1.0;
  // The planned substep: its start, dt, and the sample at its midpoint with its speed bound.
  mutable MacField<D> checked_;
  mutable double checked_start_ = 0.0, checked_dt_ = 0.0, checked_max_ = 0.0;
  mutable bool checked_valid_ = false;
  mutable int samplings_ = 0;  // since the last run()
  int samplings_reported_ = 0;
  // The last midpoint: its time, speed bound and that figure's rate of change.
  bool have_last_ = false;
  double last_time_ = 0.0, last_max_ = 0.0, last_rate_ = 0.0;
  double cells_per_substep_ = 0.0;
};

}  // namespace bubblesim::cpu
