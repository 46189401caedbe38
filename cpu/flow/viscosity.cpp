#include "cpu/flow/viscosity.h"

#include <algorithm>
#include <cstddef>
#include <sstream>

#include "core/flow/solve_failure.h"
#include "core/flow/views_of.h"
#include "core/sim/simulation.h"

namespace bubblesim {
namespace {

constexpr const char* kComponentName[] = {"u_x", "u_y", "u_z"};

bool anyViscous(const RegionTable& table) {
  return std::any_of(table.rows().begin(), table.rows().end(),
                     [](const RegionInfo& r) { return r.viscosity > 0.0; });
}

}  // namespace

template <int D>
Viscosity<D>::Viscosity(const Scene& scene, ViscositySolver& solver)
    : scene_(scene), solver_(&solver) {
  for (int a = 0; a < D; ++a)
    for (int side = 0; side < 2; ++side) {
      problem_.open[a][side] = scene.boundary[a][side] == BoundaryKind::kOpen;
      problem_.no_slip[a][side] = scene.boundary[a][side] == BoundaryKind::kWallNoSlip;
    }
}

template <int D>
void Viscosity<D>::run(SimState<D>& state, double dt) {
  iterations_ = 0;
  residual_ = 0.0;
  const InterfaceState<D>& in = state.interfaces;
  if (!anyViscous(in.table)) return;

  const Grid<D>& grid = state.grid;
  cell_viscosity_.resize(grid.cellCount());
  const std::ptrdiff_t cells = static_cast<std::ptrdiff_t>(grid.cellCount());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t c = 0; c < cells; ++c)
    cell_viscosity_[static_cast<std::size_t>(c)] =
        in.table[in.chi[static_cast<std::size_t>(c)]].viscosity;
  problem_.shape = gridShape(grid);
  problem_.cell_viscosity = cell_viscosity_.data();
  for (int a = 0; a < D; ++a) problem_.face_density[a] = faceDensities(state, a).data();

  ViscositySettings settings;
  settings.tolerance = scene_.method.pressure_tolerance;
  settings.max_iterations = scene_.method.pressure_max_iterations;
  const ViscosityResult result = solver_->solve(problem_, view(state.velocity), dt, settings);
  for (int a = 0; a < result.components; ++a) {
    const ViscosityComponentResult& solved = result.component[a];
    iterations_ = std::max(iterations_, solved.iterations);
    residual_ = std::max(residual_, solved.relative_residual);
    if (!solved.converged) {
      std::ostringstream msg;
      msg << "frame " << state.frame + 1 << ", stage \"viscosity\": the solve for velocity "
          << "component " << kComponentName[a] << " did not converge: "
          << solveFailure(solved.iterations, settings.max_iterations, solved.relative_residual,
                          settings.tolerance);
      throw NumericalError(msg.str());
    }
  }
}

template class Viscosity<2>;
template class Viscosity<3>;

}  // namespace bubblesim
