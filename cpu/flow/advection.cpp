// \brief OpenMP loops of cpu/flow/advection.h over the lattice points; the formulas are the
// shared ones of core/flow/advection_kernels.h (semi-Lagrangian, MacCormack of Selle et al. 2008).
#include "cpu/flow/advection.h"

#include <stdexcept>
#include <string>
#include <vector>

#include "core/flow/advection_kernels.h"
#include "core/flow/mac_interpolation.h"

namespace bubblesim::cpu {
namespace {

void throwIf(const char* reason, const char* function) {
  if (reason) throw std::invalid_argument(std::string(function) + ": " + reason);
}

template <class PointUpdate>
void forEachLatticePoint(const Lattice& lattice, float* out, const PointUpdate& update) {
  const int nx = lattice.size[0], ny = lattice.size[1], nz = lattice.size[2];
#pragma omp parallel for collapse(2) schedule(static)
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const std::size_t index = latticeLinear(lattice, i, j, k);
        double g[3];
        latticePoint(lattice, i, j, k, g);
        out[index] = update(index, g);
      }
}

void semiLagrangianStep(const ConstMacView& velocity, const Lattice& phi, float* out, double cfl) {
  forEachLatticePoint(phi, out, [&](std::size_t, const double g[3]) {
    return semiLagrangianValue(velocity, phi, g, cfl);
  });
}

// first_order_cells (velocity faces normal to `axis` only; null for cell scalars): see
// macCormackFaceValue.
void macCormackStep(const ConstMacView& velocity, const Lattice& phi, const Lattice& forward,
                    float* out, double cfl, const unsigned char* first_order_cells = nullptr,
                    int axis = 0) {
  forEachLatticePoint(phi, out, [&](std::size_t index, const double g[3]) {
    return macCormackFaceValue(velocity, phi, forward, index, g, cfl, first_order_cells, axis);
  });
}

std::size_t pointCount(const Lattice& lattice) {
  return static_cast<std::size_t>(lattice.size[0]) * static_cast<std::size_t>(lattice.size[1]) *
         static_cast<std::size_t>(lattice.size[2]);
}

}  // namespace

void advectVelocity(const ConstMacView& in, const MacView& out, double dt, AdvectionScheme scheme,
                    const unsigned char* first_order_cells) {
  throwIf(invalidVelocityAdvectionReason(in, out), "cpu::advectVelocity");
  const double cfl = dt / in.shape.dx;
  const int dim = in.shape.dim;
  if (scheme == AdvectionScheme::kSemiLagrangian) {
    for (int a = 0; a < dim; ++a)
      semiLagrangianStep(in, faceLattice(in.shape, a, in.u[a]), out.u[a], cfl);
    return;
  }
  // MacCormack: every component's forward step first, since the backward step samples it anywhere.
  std::vector<float> forward[3];
  for (int a = 0; a < dim; ++a) {
    const Lattice phi = faceLattice(in.shape, a, in.u[a]);
    forward[a].resize(pointCount(phi));
    semiLagrangianStep(in, phi, forward[a].data(), cfl);
  }
  for (int a = 0; a < dim; ++a)
    macCormackStep(in, faceLattice(in.shape, a, in.u[a]),
                   faceLattice(in.shape, a, forward[a].data()), out.u[a], cfl, first_order_cells,
                   a);
}

void advectCellScalar(const ConstMacView& vel, const GridShape& shape, const float* phi_in,
                      float* phi_out, double dt, AdvectionScheme scheme) {
  throwIf(invalidScalarAdvectionReason(vel, shape, phi_in, phi_out), "cpu::advectCellScalar");
  const double cfl = dt / shape.dx;
  const Lattice phi = cellLattice(shape, phi_in);
  if (scheme == AdvectionScheme::kSemiLagrangian) {
    semiLagrangianStep(vel, phi, phi_out, cfl);
    return;
  }
  std::vector<float> forward(shape.cellCount());
  semiLagrangianStep(vel, phi, forward.data(), cfl);
  macCormackStep(vel, phi, cellLattice(shape, forward.data()), phi_out, cfl);
}

std::array<double, 3> sampleVelocity(const ConstMacView& in, const std::array<double, 3>& x) {
  throwIf(invalidVelocityReason(in), "cpu::sampleVelocity");
  double g[3], u[3];
  gridCoordinate(in.shape, x.data(), g);
  sampleVelocityAt(in, g, u);
  return {u[0], u[1], u[2]};
}

double sampleVelocityComponent(const ConstMacView& in, int axis, const std::array<double, 3>& x) {
  throwIf(invalidVelocityReason(in), "cpu::sampleVelocityComponent");
  if (axis < 0 || axis >= in.shape.dim)
    throw std::invalid_argument("cpu::sampleVelocityComponent: axis out of range");
  double g[3];
  gridCoordinate(in.shape, x.data(), g);
  return bubblesim::sampleVelocityComponent(in, axis, g);
}

double sampleCellScalar(const GridShape& shape, const float* phi, const std::array<double, 3>& x) {
  throwIf(invalidShapeReason(shape), "cpu::sampleCellScalar");
  if (phi == nullptr) throw std::invalid_argument("cpu::sampleCellScalar: phi is null");
  double g[3];
  gridCoordinate(shape, x.data(), g);
  return sampleLattice(cellLattice(shape, phi), g).value;
}

}  // namespace bubblesim::cpu
