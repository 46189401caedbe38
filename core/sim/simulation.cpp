#include "core/sim/simulation.h"

#include <chrono>
#include <cmath>
#include <sstream>

#include "core/sim/time_step_limits.h"

namespace bubblesim {

template <int D>
Simulation<D>::Simulation(const Scene& scene, SimState<D> state)
    : scene_(scene), state_(std::move(state)) {}

template <int D>
std::vector<std::string> Simulation<D>::stageNames() const {
  std::vector<std::string> names;
  for (const auto& s : stages_) names.push_back(s->name());
  return names;
}

template <int D>
TimeStepLimit Simulation<D>::tightestLimit() const {
  TimeStepLimit best =
      advectiveLimit(scene_.time.cfl, state_.grid.dx(), state_.velocity.maxAbsComponent());
  for (const auto& s : stages_) {
    const TimeStepLimit l = s->limit(state_);
    if (l.dt < best.dt) best = l;
  }
  return best;
}

template <int D>
void Simulation<D>::checkFinite(const std::string& stage) const {
  auto fail = [&](const char* field) {
    std::ostringstream msg;
    msg << "numerical blow-up in frame " << state_.frame + 1 << ", stage \"" << stage
        << "\": " << field << " holds NaN or Inf (t = " << state_.time
        << " s); nothing of this frame was written";
    throw NumericalError(msg.str());
  };
  for (int a = 0; a < D; ++a)
    for (float v : state_.velocity.component(a))
      if (!std::isfinite(v)) fail("velocity");
  const Field<float, D>& phi = state_.interfaces.phi_global;
  for (std::size_t n = 0; n < phi.size(); ++n)
    if (!std::isfinite(phi[n])) fail("phi_G");
}

template <int D>
FrameStats Simulation<D>::advanceFrame(const std::atomic<bool>* stop) {
  using Clock = std::chrono::steady_clock;
  FrameStats stats;
  stats.frame = state_.frame + 1;
  const double frame_dt = 1.0 / scene_.time.fps;
  const double end = stats.frame * frame_dt;
  double smallest = std::numeric_limits<double>::infinity();
  for (const auto& s : stages_) stats.stage_seconds[s->name()] = 0.0;

  while (state_.time < end - 1e-12 * frame_dt) {
    if (stop && stop->load()) {
      stats.interrupted = true;
      return stats;
    }
    const TimeStepLimit limit = tightestLimit();
    const double remaining = end - state_.time;
    const int substeps_left = scene_.time.max_substeps - stats.substeps;
    if (limit.dt * substeps_left < remaining * (1 - 1e-9)) {
      std::ostringstream msg;
      msg << "frame " << stats.frame << ": the " << limit.name << " limit (dt = " << limit.dt
          << " s) needs more than /time/max_substeps = " << scene_.time.max_substeps
          << " substeps per frame; raise /time/max_substeps or lower /time/fps";
      throw NumericalError(msg.str());
    }
    const double dt = std::min(limit.dt, remaining);
    if (limit.dt < remaining && limit.dt < smallest) {
      smallest = limit.dt;
      stats.dt_limit = limit.name;
    }
    for (const auto& s : stages_) {
      const auto t0 = Clock::now();
      s->run(state_, dt);
      stats.stage_seconds[s->name()] += std::chrono::duration<double>(Clock::now() - t0).count();
      checkFinite(s->name());
      for (const auto& [figure, value] : s->diagnostics()) {
        const std::string key = s->name() + "." + figure;
        auto it = stats.diagnostics.find(key);
        if (it == stats.diagnostics.end() || value > it->second) stats.diagnostics[key] = value;
      }
    }
    state_.time = (remaining - dt <= 1e-12 * frame_dt) ? end : state_.time + dt;
    ++stats.substeps;
    ++state_.substep;
  }
  state_.frame = stats.frame;
  stats.time = state_.time;
  return stats;
}

template class Simulation<2>;
template class Simulation<3>;

}  // namespace bubblesim
