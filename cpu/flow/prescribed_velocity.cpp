#include "cpu/flow/prescribed_velocity.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/scene/scene_error.h"
#include "core/sim/simulation.h"
#include "core/sim/state_bytes.h"
#include "core/sim/time_step_limits.h"

namespace bubblesim::cpu {
namespace {

template <int D>
Point worldPoint(const Vec<D>& x) {
  Point p{0.0, 0.0, 0.0};
  for (int a = 0; a < D; ++a) p[a] = x[a];
  return p;
}

}  // namespace

FaceSampler::FaceSampler(const VelocityFieldSpec& field, int dimension) : field_(field) {
  evaluators_.emplace_back(dimension, field.expressions);
}

template <int D>
double FaceSampler::sample(const Grid<D>& grid, double t, MacField<D>* out) {
  const int threads = std::max(1, omp_get_max_threads());
  while (static_cast<int>(evaluators_.size()) < threads) evaluators_.push_back(evaluators_[0]);
  double sum_of_squares = 0.0;  // of each axis' largest |u_a|: speedBound() of the samples
  bool finite = true;
  for (int a = 0; a < D; ++a) {
    const long n = static_cast<long>(grid.faceCount(a));
    float* values = out ? out->component(a).data() : nullptr;
    double largest = 0.0;
#pragma omp parallel num_threads(threads) reduction(max : largest) reduction(&& : finite)
    {
      VelocityEvaluator& u = evaluators_[static_cast<std::size_t>(omp_get_thread_num())];
#pragma omp for schedule(static)
      for (long f = 0; f < n; ++f) {
        const Point x = worldPoint<D>(grid.faceCenter(a, grid.faceFromLinear(a, f)));
        const double v = u.component(a, x, t);
        finite = finite && std::isfinite(v);
        largest = std::max(largest, std::abs(v));
        if (values) values[f] = static_cast<float>(v);
      }
    }
    sum_of_squares += largest * largest;
  }
  const double bound = std::sqrt(sum_of_squares);
  if (finite) return bound;
  // Name the first face where the field is not finite (a scene error found while running).
  VelocityEvaluator& u = evaluators_[0];
  for (int a = 0; a < D; ++a)
    for (std::size_t f = 0; f < grid.faceCount(a); ++f) {
      const Point x = worldPoint<D>(grid.faceCenter(a, grid.faceFromLinear(a, f)));
      const double v = u.component(a, x, t);
      if (std::isfinite(v)) continue;
      std::ostringstream msg;
      msg << "\"" << field_.expressions[a] << "\" is " << v << " at (";
      for (int b = 0; b < D; ++b) msg << (b ? ", " : "") << x[b];
      msg << ") at t = " << t << " s; the velocity must be finite everywhere in the domain";
      throw SceneError(field_.pointers[a], msg.str());
    }
  return bound;
}

template <int D>
double FaceSampler::fill(double t, MacField<D>& velocity) {
  return sample<D>(velocity.grid(), t, &velocity);
}

template <int D>
double FaceSampler::speedBound(const Grid<D>& grid, double t) {
  return sample<D>(grid, t, nullptr);
}

template <int D>
void fillVelocity(const VelocityFieldSpec& field, double t, MacField<D>& velocity) {
  FaceSampler(field, D).fill(t, velocity);
}

template <int D>
double PrescribedVelocity<D>::sampleSteady(const Grid<D>& grid) const {
  if (steady_max_ < 0) {
    steady_ = MacField<D>(grid);
    steady_max_ = sampler_.fill(0.0, steady_);
  }
  return steady_max_;
}

template <int D>
double PrescribedVelocity<D>::predictStep(double start, int frame, double u_max, double dx) const {
  const double reach = cfl_ * dx;  // dt · |u|_bound may not exceed this
  double dt = std::numeric_limits<double>::infinity();
  if (have_last_) {
    // |u|_bound at start + dt/2 ~ a + b·dt, a growing figure extrapolated from the last two
    // midpoints (a shrinking one is taken as it was); the largest dt with dt·(a + b·dt) <= reach.
    const double rate = std::max(0.0, last_rate_);
    const double a = last_max_ + rate * (start - last_time_);
    const double b = 0.5 * rate;
    if (a > 0 || b > 0) dt = 2.0 * reach / (a + std::sqrt(a * a + 4.0 * b * reach));
  }
  dt = std::min(dt, advectiveLimit(cfl_, dx, u_max).dt);
  // The frame's end, computed as Simulation<D>::advanceFrame does, so the dt it takes is this one.
  return std::min(dt, (frame + 1) * frame_seconds_ - start);
}

template <int D>
void PrescribedVelocity<D>::check(const Grid<D>& grid, double start, double dt) const {
  if (checked_.grid().cellCount() != grid.cellCount()) checked_ = MacField<D>(grid);
  checked_start_ = start;
  checked_dt_ = dt;
  checked_max_ = sampler_.fill(start + 0.5 * dt, checked_);
  checked_valid_ = true;
  ++samplings_;
}

template <int D>
void PrescribedVelocity<D>::saveState(std::vector<char>& out) const {
  using namespace state_bytes;
  put<std::uint8_t>(out, checked_valid_ ? 1 : 0);
  if (checked_valid_) {
    put(out, checked_start_);
    put(out, checked_dt_);
    put(out, checked_max_);
    for (int a = 0; a < D; ++a) putVector(out, checked_.component(a));
  }
  put<std::int32_t>(out, samplings_);
  put<std::uint8_t>(out, have_last_ ? 1 : 0);
  put(out, last_time_);
  put(out, last_max_);
  put(out, last_rate_);
}

template <int D>
void PrescribedVelocity<D>::loadState(const SimState<D>& state, const char*& p, const char* end) {
  using namespace state_bytes;
  checked_valid_ = get<std::uint8_t>(p, end) != 0;
  if (checked_valid_) {
    checked_start_ = get<double>(p, end);
    checked_dt_ = get<double>(p, end);
    checked_max_ = get<double>(p, end);
    checked_ = MacField<D>(state.grid);
    for (int a = 0; a < D; ++a) {
      std::vector<float> faces;
      getVector(p, end, faces);
      if (faces.size() != checked_.component(a).size())
        throw StateFormatError("prescribed_velocity: planned sample does not fit the grid");
      checked_.component(a) = std::move(faces);
    }
  }
  samplings_ = get<std::int32_t>(p, end);
  have_last_ = get<std::uint8_t>(p, end) != 0;
  last_time_ = get<double>(p, end);
  last_max_ = get<double>(p, end);
  last_rate_ = get<double>(p, end);
}

template <int D>
TimeStepLimit PrescribedVelocity<D>::limit(const SimState<D>& state) const {
  const double dx = state.grid.dx();
  try {
    if (!sampler_.dependsOnTime()) return advectiveLimit(cfl_, dx, sampleSteady(state.grid));
    if (!checked_valid_ || checked_start_ != state.time) {  // the first substep
      double u_max = bubblesim::speedBound(state.velocity);
      if (!have_last_) {
        u_max = sampler_.speedBound(state.grid, state.time);
        ++samplings_;
      }
      check(state.grid, state.time, predictStep(state.time, state.frame, u_max, dx));
    }
    // A failing check: dt becomes cfl·dx / |u|_bound at the midpoint, sampled anew.
    for (int attempt = 0; attempt < 4 && checked_max_ * checked_dt_ > cfl_ * dx * (1 + 1e-9);
         ++attempt)
      check(state.grid, state.time, cfl_ * dx / checked_max_);
  } catch (const SceneError& e) {  // found while running: the frame fails (exit 70)
    throw NumericalError(e.what());
  }
  TimeStepLimit l;
  if (checked_max_ > 0) l = {checked_dt_, "cfl"};
  return l;
}

template <int D>
void PrescribedVelocity<D>::run(SimState<D>& state, double dt) {
  const double dx = state.grid.dx();
  if (!sampler_.dependsOnTime()) {
    const double largest = sampleSteady(state.grid);  // done by limit() before the first substep
    for (int a = 0; a < D; ++a) state.velocity.component(a) = steady_.component(a);
    cells_per_substep_ = largest * dt / dx;
    samplings_reported_ = samplings_;
    samplings_ = 0;
    return;
  }
  const double midpoint = state.time + 0.5 * dt;
  try {
    double largest = checked_max_;
    if (checked_valid_ && checked_start_ == state.time && checked_dt_ == dt) {
      std::swap(state.velocity, checked_);  // the planned substep: sampled already
    } else {
      largest = sampler_.fill(midpoint, state.velocity);
      ++samplings_;
    }
    cells_per_substep_ = largest * dt / dx;
    if (have_last_ && midpoint > last_time_)
      last_rate_ = (largest - last_max_) / (midpoint - last_time_);
    have_last_ = true;
    last_time_ = midpoint;
    last_max_ = largest;

    // Plan the next substep from where Simulation<D>::advanceFrame will put the time.
    const double end = (state.frame + 1) * frame_seconds_;
    const bool frame_ends = end - state.time - dt <= 1e-12 * frame_seconds_;
    const double next = frame_ends ? end : state.time + dt;
    const int next_frame = frame_ends ? state.frame + 1 : state.frame;
    try {
      check(state.grid, next,
            predictStep(next, next_frame, bubblesim::speedBound(state.velocity), dx));
    } catch (const SceneError&) {
      // The field fails ahead of time: limit() samples the next substep again and reports it
      // then, in the frame that needs it, so this frame still completes and is written.
      checked_valid_ = false;
    }
    samplings_reported_ = samplings_;  // since the last run(): this substep's samplings
    samplings_ = 0;
  } catch (const SceneError& e) {
    throw NumericalError(e.what());
  }
}

template double FaceSampler::fill<2>(double, MacField<2>&);
template double FaceSampler::fill<3>(double, MacField<3>&);
template double FaceSampler::speedBound<2>(const Grid<2>&, double);
template double FaceSampler::speedBound<3>(const Grid<3>&, double);
template void fillVelocity<2>(const VelocityFieldSpec&, double, MacField<2>&);
template void fillVelocity<3>(const VelocityFieldSpec&, double, MacField<3>&);
template class PrescribedVelocity<2>;
template class PrescribedVelocity<3>;

}  // namespace bubblesim::cpu
