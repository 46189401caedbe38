// \brief Per-face arithmetic of the implicit viscous step (core/flow/viscosity_solver.h; the
// discretisation is described in cpu/flow/viscosity.h), shared verbatim by the CPU solver
// (cpu/flow/viscosity_cg.cpp) and the CUDA kernels (cuda/viscosity_cg.cu). Inline plain C++,
// __host__ __device__ under nvcc.
//
// A face of component `axis` is given by its lattice coordinates p[3] (p[2] = 0 in 2D) on the
// lattice of GridShape::faceCount(axis) points, stored at p0 + size0 (p1 + size1 p2).
#pragma once

#include <cstddef>

#include "core/flow/flow_views.h"
#include "core/flow/mac_interpolation.h"
#include "core/flow/viscosity_solver.h"

namespace bubblesim {

// The face lattice of component `axis`: n + 1 points along it.
struct FaceLattice {
  int dim = 3;
  int size[3] = {1, 1, 1};
  std::size_t stride[3] = {1, 1, 1};  // linear offset of a step along each axis

  BUBBLESIM_HOST_DEVICE FaceLattice(const GridShape& shape, int axis) : dim(shape.dim) {
    std::size_t s = 1;
    for (int b = 0; b < 3; ++b) {
      size[b] = shape.n[b] + (b == axis ? 1 : 0);
      stride[b] = s;
      s *= static_cast<std::size_t>(size[b]);
    }
  }
  BUBBLESIM_HOST_DEVICE std::size_t points() const {
    return stride[2] * static_cast<std::size_t>(size[2]);
  }
  BUBBLESIM_HOST_DEVICE std::size_t index(const int p[3]) const {
    return static_cast<std::size_t>(p[0]) + stride[1] * static_cast<std::size_t>(p[1]) +
           stride[2] * static_cast<std::size_t>(p[2]);
  }
  BUBBLESIM_HOST_DEVICE void coordinates(std::size_t index, int p[3]) const {
    for (int b = 0; b < 3; ++b) {
      p[b] = static_cast<int>(index % static_cast<std::size_t>(size[b]));
      index /= static_cast<std::size_t>(size[b]);
    }
  }
};

// The faces of component `axis` that the step solves for: all but the wall-normal ones.
BUBBLESIM_HOST_DEVICE inline bool isViscousUnknown(const ViscosityProblem& problem, int axis,
                                                   const int face[3]) {
  if (face[axis] == 0) return problem.open[axis][0];
  if (face[axis] == problem.shape.n[axis]) return problem.open[axis][1];
  return true;
}

// μ of cell c, its coordinates clamped to the grid.
BUBBLESIM_HOST_DEVICE inline double clampedCellViscosity(const ViscosityProblem& problem,
                                                         const int c[3]) {
  const GridShape& s = problem.shape;
  std::size_t linear = 0;
  for (int b = 2; b >= 0; --b) {
    const int clamped = c[b] < 0 ? 0 : (c[b] >= s.n[b] ? s.n[b] - 1 : c[b]);
    linear = linear * static_cast<std::size_t>(s.n[b]) + static_cast<std::size_t>(clamped);
  }
  return problem.cell_viscosity[linear];
}

// μ on the edge between the faces `face` and `face + e_across` of component `axis`: the
// harmonic mean of the four cells at (axis − 1 or 0, across 0 or +1) around it, clamped to the
// grid at the boundary; 0 when any of them is inviscid (cpu/flow/viscosity.h says why).
BUBBLESIM_HOST_DEVICE inline double edgeViscosity(const ViscosityProblem& problem,
                                                  const int face[3], int axis, int across) {
  double inverse_sum = 0.0;
  for (int da = -1; da <= 0; ++da)
    for (int db = 0; db <= 1; ++db) {
      int cell[3] = {face[0], face[1], face[2]};
      cell[axis] += da;
      cell[across] += db;
      const double mu = clampedCellViscosity(problem, cell);
      if (!(mu > 0.0)) return 0.0;
      inverse_sum += 1.0 / mu;
    }
  return 4.0 / inverse_sum;
}

// The pre-step velocity of component `axis` at `face`, wall-normal faces read as their 0.
BUBBLESIM_HOST_DEVICE inline double preStepVelocity(const ViscosityProblem& problem,
                                                    const ConstMacView& u, int axis,
                                                    const int face[3]) {
  if (!isViscousUnknown(problem, axis, face)) return 0.0;
  const FaceLattice lattice(problem.shape, axis);
  return static_cast<double>(u.u[axis][lattice.index(face)]);
}

// [∇·(μ ∂u/∂x_a)] on a face of component a = axis, from the pre-step velocity:
// Σ_b ∂_b(μ ∂_a u_b), the b = a flux at cell centres and the b ≠ a fluxes on the same edges (and
// with the same μ) as the implicit shear. Across an open side the ghost mirrors the interior,
// so ∂_a vanishes there.
BUBBLESIM_HOST_DEVICE inline double transposeStress(const ViscosityProblem& problem,
                                                    const ConstMacView& u, const int face[3],
                                                    int axis) {
  const GridShape& s = problem.shape;
  const double dx = s.dx;
  double stress = 0.0;
  for (int side = 0; side < 2; ++side) {
    int cell[3] = {face[0], face[1], face[2]};
    if (!side) cell[axis] -= 1;
    if (cell[axis] < 0 || cell[axis] >= s.n[axis]) continue;
    int next[3] = {cell[0], cell[1], cell[2]};
    next[axis] += 1;
    const double gradient =
        (preStepVelocity(problem, u, axis, next) - preStepVelocity(problem, u, axis, cell)) / dx;
    const double flux = clampedCellViscosity(problem, cell) * gradient;
    stress += side ? flux : -flux;
  }
  const int last_cell = s.n[axis] - 1;
  for (int b = 0; b < s.dim; ++b) {
    if (b == axis) continue;
    for (int side = 0; side < 2; ++side) {
      int edge[3] = {face[0], face[1], face[2]};
      if (!side) edge[b] -= 1;
      // u_b on the two b-faces that meet at the edge, on either side of it along `axis`.
      int high[3] = {edge[0], edge[1], edge[2]};
      high[b] += 1;
      int low[3] = {high[0], high[1], high[2]};
      low[axis] -= 1;
      if (high[axis] > last_cell) high[axis] = last_cell;
      if (low[axis] < 0) low[axis] = 0;
      const double gradient =
          (preStepVelocity(problem, u, b, high) - preStepVelocity(problem, u, b, low)) / dx;
      const double flux = edgeViscosity(problem, edge, axis, b) * gradient;
      stress += side ? flux : -flux;
    }
  }
  return stress / dx;
}

// Row `face` of component `axis`'s system; the row 1·x = 0 (and start 0) on faces that are not
// unknowns.
struct ViscousRow {
  double diagonal = 1.0;
  double coupling[3] = {0.0, 0.0, 0.0};
  double rhs = 0.0;
  double start = 0.0;  // the warm start: the pre-step velocity
};

BUBBLESIM_HOST_DEVICE inline ViscousRow assembleViscousRow(const ViscosityProblem& problem,
                                                           const ConstMacView& u, int axis,
                                                           const int face[3], double dt) {
  ViscousRow row;
  if (!isViscousUnknown(problem, axis, face)) return row;
  const GridShape& s = problem.shape;
  const FaceLattice lattice(s, axis);
  const std::size_t f = lattice.index(face);
  const double inv_dx2 = 1.0 / (s.dx * s.dx);
  const double rho = problem.face_density[axis][f];
  double diagonal = rho / dt;
  // Along `axis`: the fluxes at the centres of the cells on either side. Outside an open side
  // the ghost mirrors the face: no flux. A wall-normal neighbour is a known 0.
  for (int side = 0; side < 2; ++side) {
    int cell[3] = {face[0], face[1], face[2]};
    if (!side) cell[axis] -= 1;
    if (cell[axis] < 0 || cell[axis] >= s.n[axis]) continue;
    const double c = clampedCellViscosity(problem, cell) * inv_dx2;
    diagonal += c;
    int next[3] = {face[0], face[1], face[2]};
    next[axis] += 1;
    if (side == 1 && isViscousUnknown(problem, axis, next)) row.coupling[axis] = c;
  }
  // Across: the shear fluxes on the edges; past the boundary a ghost per the side's kind.
  for (int b = 0; b < s.dim; ++b) {
    if (b == axis) continue;
    for (int side = 0; side < 2; ++side) {
      int neighbour[3] = {face[0], face[1], face[2]};
      neighbour[b] += side ? 1 : -1;
      const double c = edgeViscosity(problem, side ? face : neighbour, axis, b) * inv_dx2;
      if (neighbour[b] >= 0 && neighbour[b] < lattice.size[b]) {
        diagonal += c;
        if (side == 1) row.coupling[b] = c;
      } else if (problem.no_slip[b][side]) {
        diagonal += 2.0 * c;  // ghost = −u: u = 0 on the wall, half a cell away
      }                       // free slip, open: ghost = u, no flux
    }
  }
  row.diagonal = diagonal;
  row.start = static_cast<double>(u.u[axis][f]);
  row.rhs = rho / dt * row.start + transposeStress(problem, u, face, axis);
  return row;
}

// An assembled system as the operator reads it.
struct ViscousOperator {
  FaceLattice lattice;
  const double* diagonal;
  const double* coupling[3];
};

// Row f (at `face`) of A·x: the diagonal minus the couplings to the 2·dim lattice neighbours.
BUBBLESIM_HOST_DEVICE inline double viscousOperatorRow(const ViscousOperator& op, const double* x,
                                                       std::size_t f, const int face[3]) {
  double value = op.diagonal[f] * x[f];
  for (int b = 0; b < op.lattice.dim; ++b) {
    const std::size_t step = op.lattice.stride[b];
    if (face[b] + 1 < op.lattice.size[b]) value -= op.coupling[b][f] * x[f + step];
    if (face[b] > 0) value -= op.coupling[b][f - step] * x[f - step];
  }
  return value;
}

}  // namespace bubblesim
