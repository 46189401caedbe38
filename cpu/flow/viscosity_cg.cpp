#include "cpu/flow/viscosity_cg.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "core/flow/viscosity_kernels.h"

namespace bubblesim::cpu {
namespace {

// Below this many lattice points a loop runs on one thread: a CG iteration is a few such loops,
// and on small grids the fork/join would cost more than the work.
constexpr std::ptrdiff_t kParallelPoints = 8192;

// A lattice is walked by rows: the runs of points along x at fixed (y, z).
std::ptrdiff_t rowCount(const FaceLattice& lattice) {
  return static_cast<std::ptrdiff_t>(lattice.size[1]) * lattice.size[2];
}

bool worthThreads(const FaceLattice& lattice) {
  return static_cast<std::ptrdiff_t>(lattice.points()) >= kParallelPoints;
}

// visit(linear index, lattice point) for every point, rows in parallel.
template <typename Visit>
void forEachPoint(const FaceLattice& lattice, Visit visit) {
  const std::ptrdiff_t rows = rowCount(lattice);
#pragma omp parallel for schedule(static) if (worthThreads(lattice))
  for (std::ptrdiff_t row = 0; row < rows; ++row) {
    int p[3] = {0, static_cast<int>(row % lattice.size[1]),
                static_cast<int>(row / lattice.size[1])};
    const std::size_t first = static_cast<std::size_t>(row) * lattice.stride[1];
    for (int i = 0; i < lattice.size[0]; ++i) {
      p[0] = i;
      visit(first + static_cast<std::size_t>(i), p);
    }
  }
}

// Σ term(linear index, lattice point): one thread per row, then the rows in order, so the sum
// does not depend on the thread count.
template <typename Term>
double sumOverPoints(const FaceLattice& lattice, std::vector<double>& row_sums, Term term) {
  const std::ptrdiff_t rows = rowCount(lattice);
  row_sums.resize(static_cast<std::size_t>(rows));
#pragma omp parallel for schedule(static) if (worthThreads(lattice))
  for (std::ptrdiff_t row = 0; row < rows; ++row) {
    int p[3] = {0, static_cast<int>(row % lattice.size[1]),
                static_cast<int>(row / lattice.size[1])};
    const std::size_t first = static_cast<std::size_t>(row) * lattice.stride[1];
    double sum = 0.0;
    for (int i = 0; i < lattice.size[0]; ++i) {
      p[0] = i;
      sum += term(first + static_cast<std::size_t>(i), p);
    }
    row_sums[static_cast<std::size_t>(row)] = sum;
  }
  double total = 0.0;
  for (double s : row_sums) total += s;
  return total;
}

ViscousOperator operatorOf(const ViscosityProblem& problem, const ViscousSystem& system) {
  ViscousOperator op{FaceLattice(problem.shape, system.axis), system.diagonal.data(), {}};
  for (int b = 0; b < problem.shape.dim; ++b) op.coupling[b] = system.coupling[b].data();
  return op;
}

}  // namespace

void assembleViscousSystem(const ViscosityProblem& problem, const ConstMacView& u, int axis,
                           double dt, ViscousSystem& system) {
  const FaceLattice lattice(problem.shape, axis);
  const std::size_t faces = lattice.points();
  system.axis = axis;
  system.diagonal.resize(faces);
  system.rhs.resize(faces);
  system.solution.resize(faces);
  for (int b = 0; b < 3; ++b) system.coupling[b].resize(b < problem.shape.dim ? faces : 0);
  forEachPoint(lattice, [&](std::size_t f, const int* face) {
    const ViscousRow row = assembleViscousRow(problem, u, axis, face, dt);
    system.diagonal[f] = row.diagonal;
    for (int b = 0; b < problem.shape.dim; ++b) system.coupling[b][f] = row.coupling[b];
    system.rhs[f] = row.rhs;
    system.solution[f] = row.start;
  });
}

void applyViscousOperator(const ViscosityProblem& problem, const ViscousSystem& system,
                          const double* x, double* ax) {
  const ViscousOperator op = operatorOf(problem, system);
  forEachPoint(op.lattice,
               [&](std::size_t f, const int* face) { ax[f] = viscousOperatorRow(op, x, f, face); });
}

// Jacobi-preconditioned CG on the assembled system, from its solution (the warm start). Faces
// that are not unknowns have the row 1·x = 0 and stay 0.
ViscosityComponentResult ViscositySolverCpu::solveComponent(const ViscosityProblem& problem,
                                                            const ViscositySettings& settings) {
  ViscosityComponentResult result;
  const ViscousOperator op = operatorOf(problem, system_);
  const FaceLattice& lattice = op.lattice;
  const std::size_t faces = lattice.points();
  const std::vector<double>& b = system_.rhs;
  const std::vector<double>& diagonal = system_.diagonal;
  std::vector<double>& x = system_.solution;
  std::vector<double>& r = residual_;
  std::vector<double>& d = direction_;
  std::vector<double>& q = product_;
  r.assign(faces, 0.0);
  d.assign(faces, 0.0);
  q.assign(faces, 0.0);

  const double b_norm = std::sqrt(
      sumOverPoints(lattice, row_sums_, [&](std::size_t f, const int*) { return b[f] * b[f]; }));
  if (b_norm == 0.0) {
    std::fill(x.begin(), x.end(), 0.0);
    result.converged = true;
    return result;
  }
  const double target = settings.tolerance * b_norm;
  auto trueResidualNorm = [&] {
    return std::sqrt(sumOverPoints(lattice, row_sums_, [&](std::size_t f, const int* p) {
      r[f] = b[f] - viscousOperatorRow(op, x.data(), f, p);
      return r[f] * r[f];
    }));
  };

  double r_norm = trueResidualNorm();
  // Restarts from the true residual if the recursive one claims convergence too early.
  while (r_norm > target && result.iterations < settings.max_iterations) {
    double rz = sumOverPoints(lattice, row_sums_, [&](std::size_t f, const int*) {
      d[f] = r[f] / diagonal[f];
      return r[f] * d[f];
    });
    const int iterations_before = result.iterations;
    while (result.iterations < settings.max_iterations) {
      const double dq = sumOverPoints(lattice, row_sums_, [&](std::size_t f, const int* p) {
        q[f] = viscousOperatorRow(op, d.data(), f, p);
        return d[f] * q[f];
      });
      if (!(dq > 0.0) || !(rz > 0.0)) break;
      const double alpha = rz / dq;
      const double rr = sumOverPoints(lattice, row_sums_, [&](std::size_t f, const int*) {
        x[f] += alpha * d[f];
        r[f] -= alpha * q[f];
        return r[f] * r[f];
      });
      ++result.iterations;
      if (std::sqrt(rr) <= target) break;
      const double rz_next = sumOverPoints(
          lattice, row_sums_, [&](std::size_t f, const int*) { return r[f] * r[f] / diagonal[f]; });
      const double beta = rz_next / rz;
      forEachPoint(lattice,
                   [&](std::size_t f, const int*) { d[f] = r[f] / diagonal[f] + beta * d[f]; });
      rz = rz_next;
    }
    r_norm = trueResidualNorm();
    if (result.iterations == iterations_before) break;  // breakdown: no progress possible
  }
  result.relative_residual = r_norm / b_norm;
  result.converged = r_norm <= target;
  return result;
}

ViscosityResult ViscositySolverCpu::solve(const ViscosityProblem& problem, const MacView& velocity,
                                          double dt, const ViscositySettings& settings) {
  const int dim = problem.shape.dim;
  ConstMacView pre_step{problem.shape, {nullptr, nullptr, nullptr}};
  for (int a = 0; a < dim; ++a) {
    pre_step_[a].assign(velocity.u[a], velocity.u[a] + problem.shape.faceCount(a));
    pre_step.u[a] = pre_step_[a].data();
  }
  ViscosityResult result;
  for (int axis = 0; axis < dim; ++axis) {
    assembleViscousSystem(problem, pre_step, axis, dt, system_);
    const ViscosityComponentResult solved = solveComponent(problem, settings);
    result.component[result.components++] = solved;
    if (!solved.converged) break;
    float* u = velocity.u[axis];
    forEachPoint(FaceLattice(problem.shape, axis), [&](std::size_t f, const int* face) {
      if (isViscousUnknown(problem, axis, face)) u[f] = static_cast<float>(system_.solution[f]);
    });
  }
  return result;
}

}  // namespace bubblesim::cpu
