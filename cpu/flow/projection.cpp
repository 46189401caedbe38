#include "cpu/flow/projection.h"

#include <cmath>
#include <sstream>

#include "core/flow/solve_failure.h"
#include "core/flow/views_of.h"
#include "core/sim/simulation.h"
#include "core/sim/state_bytes.h"
#include "core/sim/time_step_limits.h"
#include "cpu/sources/nozzle.h"

namespace bubblesim {

template <int D>
Projection<D>::Projection(const Scene& scene, PoissonSolver& solver)
    : scene_(scene), solver_(solver) {}

template <int D>
TimeStepLimit Projection<D>::limit(const SimState<D>& state) const {
  // Gravity is applied here: bound the step by the speed it can add within one step too
  // (u_max + sqrt(|g| dx), after Bridson's estimate), so a fluid at rest does not take a
  // whole frame in one step.
  double g2 = 0.0;
  for (int a = 0; a < D; ++a) g2 += scene_.gravity[a] * scene_.gravity[a];
  const double dx = state.grid.dx();
  // A source pours at its speed from the substep it starts in, before u_G holds it.
  double inflow = 0.0;
  for (const SourceSpec& source : scene_.sources)
    if (cpu::pours(source, state.time)) inflow = std::max(inflow, source.speed);
  const double speed = std::max(speedBound(state.velocity), inflow);
  const TimeStepLimit advective =
      advectiveLimit(scene_.time.cfl, dx, speed + std::sqrt(std::sqrt(g2) * dx));
  const TimeStepLimit capillary =
      capillaryLimit(state.interfaces.table, scene_.surface_tension, dx);
  return capillary.dt < advective.dt ? capillary : advective;
}

// The substep: u* = u + g Δt with the face coefficients and jumps, the Poisson problem with the
// volume-control targets, then u = u* − Δt w_f ∇(p − J).
template <int D>
void Projection<D>::run(SimState<D>& state, double dt) {
  resizeWorkspace(state);
  addGravityAndSetFaces(state, dt);
  assembleRightHandSide(state, dt, volumeControlTargets(state, dt));
  solvePressure(state);
  subtractPressureGradient(state, dt);
}

template <int D>
void Projection<D>::resizeWorkspace(const SimState<D>& state) {
  const Grid<D>& grid = state.grid;
  const std::size_t cells = grid.cellCount();
  for (int a = 0; a < D; ++a) {
    weight_[a].assign(grid.faceCount(a), 0.0f);
    jump_[a].assign(grid.faceCount(a), 0.0f);
  }
  rhs_.assign(cells, 0.0f);
  if (pressure_.size() != cells) pressure_.assign(cells, 0.0);
  const std::size_t regions = static_cast<std::size_t>(state.interfaces.table.size());
  // Regions split off (docs/method.md §4 step 4) start with no accumulated error.
  if (volume_error_integral_.size() < regions) volume_error_integral_.resize(regions, 0.0);
}

// Gravity, closed walls, face coefficients w_f = 1/ρ_f and the jumps k·γ·κ on interface faces
// (k = 2 on a gas–gas film: two surfaces); then the pouring sources' nozzles.
template <int D>
void Projection<D>::addGravityAndSetFaces(SimState<D>& state, double dt) {
  const Grid<D>& grid = state.grid;
  const InterfaceState<D>& in = state.interfaces;
  const RegionTable& table = in.table;
  const double gamma = scene_.surface_tension;
  const bool curvature = state.interface_curvature.grid().cellCount() == grid.cellCount();
  for (int a = 0; a < D; ++a) {
    std::vector<float>& u = state.velocity.component(a);
    const float g = static_cast<float>(scene_.gravity[a] * dt);
    const bool open_low = scene_.boundary[a][0] == BoundaryKind::kOpen;
    const bool open_high = scene_.boundary[a][1] == BoundaryKind::kOpen;
    const std::vector<double>& density = faceDensities(state, a);
    const std::ptrdiff_t faces = static_cast<std::ptrdiff_t>(u.size());
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t f = 0; f < faces; ++f) {
      const Index<D> hi = grid.faceFromLinear(a, static_cast<std::size_t>(f));
      const bool low_edge = hi[a] == 0, high_edge = hi[a] == grid.resolution()[a];
      if ((low_edge && !open_low) || (high_edge && !open_high)) {
        u[f] = 0.0f;
        continue;
      }
      u[f] += g;
      weight_[a][f] = static_cast<float>(1.0 / density[static_cast<std::size_t>(f)]);
      if (low_edge || high_edge) continue;
      Index<D> lo = hi;
      lo[a] -= 1;
      const int ra = in.chi(lo), rb = in.chi(hi);
      if (ra == rb) continue;
      if (gamma > 0 && curvature) {
        const bool film = table[ra].kind == PhaseKind::kGas && table[rb].kind == PhaseKind::kGas;
        jump_[a][f] = static_cast<float>((film ? 2.0 : 1.0) * gamma *
                                         state.interface_curvature.component(a)[f]);
      }
    }
  }
  // A pouring nozzle is a body the liquid moves through at the inflow speed: its faces are
  // prescribed (w_f = 0), its cells isolated, and the flux leaves through its far end.
  for (const SourceSpec& source : scene_.sources) {
    if (!cpu::pours(source, state.time)) continue;
    cpu::nozzleOf<D>(source, grid).forEachFace(grid, [&](int a, const Index<D>& face, float v) {
      const std::size_t f = grid.faceLinear(a, face);
      state.velocity.component(a)[f] = v;
      weight_[a][f] = 0.0f;
      jump_[a][f] = 0.0f;
    });
  }
}

// Volume control (Kim et al. 2007): a divergence target per region from the relative volume
// error and its integral, k_p = 2.3 / (25 Δt_frame), k_i = (k_p / 8)². Kim's gains are per
// frame; per substep they would grow with the substep count and swamp the Laplace pressure.
template <int D>
std::vector<double> Projection<D>::volumeControlTargets(const SimState<D>& state, double dt) {
  const InterfaceState<D>& in = state.interfaces;
  const RegionTable& table = in.table;
  const Grid<D>& grid = state.grid;
  std::vector<double> target(static_cast<std::size_t>(table.size()), 0.0);
  const double kp = 2.3 / (25.0 / scene_.time.fps), ki = (kp / 8.0) * (kp / 8.0);
  for (int r = 1; r < table.size() && scene_.method.volume_control; ++r) {
    const double v0 = table[r].rest_volume;
    if (!(v0 > 0)) continue;
    const double error = (enclosedVolume(in.phi[static_cast<std::size_t>(r)], grid) - v0) / v0;
    volume_error_integral_[static_cast<std::size_t>(r)] += error * dt;
    target[static_cast<std::size_t>(r)] =
        -(kp * error + ki * volume_error_integral_[static_cast<std::size_t>(r)]);
  }
  return target;
}

// b = (d_r − ∇·u*)/Δt − Σ_f w_f J_{c→nb} / dx², mean-free in a closed domain.
template <int D>
void Projection<D>::assembleRightHandSide(const SimState<D>& state, double dt,
                                          const std::vector<double>& target) {
  const Grid<D>& grid = state.grid;
  const double dx = grid.dx();
  const InterfaceState<D>& in = state.interfaces;
  const RegionTable& table = in.table;
  const std::size_t cells = grid.cellCount();
  std::vector<double> rhs(cells);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t s = 0; s < static_cast<std::ptrdiff_t>(cells); ++s) {
    const Index<D> c = grid.cellFromLinear(static_cast<std::size_t>(s));
    double divergence = 0.0, jumps = 0.0;
    for (int a = 0; a < D; ++a) {
      Index<D> up = c;
      up[a] += 1;
      const std::size_t fl = grid.faceLinear(a, c), fh = grid.faceLinear(a, up);
      divergence += (state.velocity.component(a)[fh] - state.velocity.component(a)[fl]) / dx;
      jumps += weight_[a][fh] * jump_[a][fh] - weight_[a][fl] * jump_[a][fl];
    }
    rhs[static_cast<std::size_t>(s)] =
        (target[static_cast<std::size_t>(in.chi[s])] - divergence) / dt - jumps / (dx * dx);
  }
  // A closed domain has no Dirichlet side: only a mean-free b is compatible. Remove the mean
  // in double here (the solver's float b could not represent the difference).
  bool open = false;
  for (int a = 0; a < D; ++a)
    open = open || scene_.boundary[a][0] == BoundaryKind::kOpen ||
           scene_.boundary[a][1] == BoundaryKind::kOpen;
  // Then pin p = 0 at the first cell through its low-x wall face: for a compatible b that is
  // the singular system's own solution (the face then carries no flux), and the solver sees a
  // definite system. The face stays a wall: the velocity update below skips wall faces.
  double mean = 0.0;
  if (!open) {
    for (double v : rhs) mean += v;
    mean /= static_cast<double>(cells);
    weight_[0][0] = static_cast<float>(1.0 / table[in.chi[0]].density);
  }
  for (std::size_t n = 0; n < cells; ++n) rhs_[n] = static_cast<float>(rhs[n] - mean);
}

template <int D>
void Projection<D>::solvePressure(const SimState<D>& state) {
  PoissonProblem problem;
  problem.shape = gridShape(state.grid);
  for (int a = 0; a < D; ++a) problem.face_weight[a] = weight_[a].data();
  PoissonSettings settings;
  settings.tolerance = scene_.method.pressure_tolerance;
  settings.max_iterations = scene_.method.pressure_max_iterations;
  last_ = solver_.solve(problem, rhs_.data(), pressure_.data(), settings);
  if (!last_.converged) {
    std::ostringstream msg;
    msg << "frame " << state.frame + 1 << ", stage \"projection\": the pressure solve did not "
        << "converge: "
        << solveFailure(last_.iterations, settings.max_iterations, last_.relative_residual,
                        settings.tolerance);
    throw NumericalError(msg.str());
  }
}

template <int D>
void Projection<D>::subtractPressureGradient(SimState<D>& state, double dt) {
  const Grid<D>& grid = state.grid;
  const double dx = grid.dx();
  // u = u* − Δt w_f (p_hi − p_lo − J_f) / dx, with p = 0 outside open sides.
  for (int a = 0; a < D; ++a) {
    std::vector<float>& u = state.velocity.component(a);
    const std::ptrdiff_t faces = static_cast<std::ptrdiff_t>(u.size());
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t f = 0; f < faces; ++f) {
      const float w = weight_[a][f];
      if (w == 0.0f) continue;
      const Index<D> hi = grid.faceFromLinear(a, static_cast<std::size_t>(f));
      const bool low_edge = hi[a] == 0, high_edge = hi[a] == grid.resolution()[a];
      if ((low_edge && scene_.boundary[a][0] != BoundaryKind::kOpen) ||
          (high_edge && scene_.boundary[a][1] != BoundaryKind::kOpen))
        continue;  // a wall (the pinned face of a closed domain)
      Index<D> lo = hi;
      lo[a] -= 1;
      const double p_hi = hi[a] < grid.resolution()[a] ? pressure_[grid.cellLinear(hi)] : 0.0;
      const double p_lo = lo[a] >= 0 ? pressure_[grid.cellLinear(lo)] : 0.0;
      u[f] -= static_cast<float>(dt * w * (p_hi - p_lo - jump_[a][f]) / dx);
    }
  }
}

template <int D>
void Projection<D>::saveState(std::vector<char>& out) const {
  state_bytes::putVector(out, volume_error_integral_);
  state_bytes::putVector(out, pressure_);
}

template <int D>
void Projection<D>::loadState(const SimState<D>&, const char*& p, const char* end) {
  state_bytes::getVector(p, end, volume_error_integral_);
  state_bytes::getVector(p, end, pressure_);
}

template class Projection<2>;
template class Projection<3>;

}  // namespace bubblesim
