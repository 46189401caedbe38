#include "apps/pipeline/stage_factory.h"

#include <optional>
#include <stdexcept>

#include "apps/pipeline/initial_state.h"
#include "apps/pipeline/trackers.h"
#include "core/sim/stage_plan.h"
#include "cpu/flow/advection.h"
#include "cpu/flow/poisson_mgpcg.h"
#include "cpu/flow/prescribed_velocity.h"
#include "cpu/flow/projection.h"
#include "cpu/flow/velocity_advection.h"
#include "cpu/flow/viscosity.h"
#include "cpu/flow/viscosity_cg.h"
#include "cpu/film/interfacial_flow.h"
#include "cpu/sources/bubble_emitters.h"
#include "cpu/sources/liquid_sources.h"
#include "cpu/topology/topology_stage.h"

#ifdef BUBBLESIM_HAVE_CUDA
#include "cuda/advection.h"
#include "cuda/poisson_mgpcg.h"
#include "cuda/viscosity_cg.h"
#endif

namespace bubblesim {
namespace {

AdvectVelocityFn velocityAdvection(Device device) {
#ifdef BUBBLESIM_HAVE_CUDA
  if (device == Device::kCuda)
    return [](const ConstMacView& in, const MacView& out, double dt, AdvectionScheme s,
              const unsigned char* first_order_cells) {
      cuda::advectVelocity(in, out, dt, s, first_order_cells);
    };
#endif
  (void)device;
  return cpu::advectVelocity;
}

#ifdef BUBBLESIM_HAVE_CUDA
using CudaMgpcg = cuda::MgpcgSolverCuda;
using CudaViscosityCg = cuda::ViscositySolverCuda;
#else  // never made: a CPU-only build does not run on Device::kCuda (resolveBackend)
using CudaMgpcg = cpu::MgpcgSolverCpu;
using CudaViscosityCg = cpu::ViscositySolverCpu;
#endif

// The backend's solver a stage delegates to, kept in `slot` for as long as the run.
template <class OnCuda, class OnCpu, class Solver>
Solver& keepSolver(Device device, std::unique_ptr<Solver>& slot) {
  if (device == Device::kCuda)
    slot = std::make_unique<OnCuda>();
  else
    slot = std::make_unique<OnCpu>();
  return *slot;
}

// The MLSLS settings a stage that makes new surfaces seeds them with; none with levelset.
std::optional<cpu::MlslsSettings> newSurfaceSeeding(const Scene& scene) {
  if (scene.method.tracker != TrackerKind::kMlsls) return std::nullopt;
  return cpu::MlslsSettings::fromScene(scene);
}

// The factory column of the stage table (core/sim/stage_plan.cpp): one case per StageId.
template <int D>
std::unique_ptr<Stage<D>> makeStage(StageId id, const Scene& scene, Device device,
                                    StageResources& resources) {
  switch (id) {
    case StageId::kLiquidSources:
      return std::make_unique<cpu::LiquidSources<D>>(scene, newSurfaceSeeding(scene));
    case StageId::kPrescribedVelocity:
      return std::make_unique<cpu::PrescribedVelocity<D>>(*scene.velocity.prescribed,
                                                          scene.time.cfl, 1.0 / scene.time.fps);
    case StageId::kAdvectInterfaces:
    case StageId::kRedistance:
    case StageId::kParticleToGrid:
    case StageId::kGridToParticle:
    case StageId::kInterfaceCurvature:
      return trackerStages<D>(scene.method.tracker)(id, scene);
    case StageId::kTopology:
      return std::make_unique<cpu::Topology<D>>(scene.method.topology, scene.events);
    case StageId::kEmitBubbles:
      return std::make_unique<cpu::BubbleEmitters<D>>(scene, newSurfaceSeeding(scene));
    case StageId::kInterfacialFlow:
      return std::make_unique<cpu::InterfacialFlow<D>>(scene);
    case StageId::kAdvectVelocity:
      return std::make_unique<VelocityAdvection<D>>(scene.method.advection,
                                                    velocityAdvection(device));
    case StageId::kViscosity:
      return std::make_unique<Viscosity<D>>(
          scene, keepSolver<CudaViscosityCg, cpu::ViscositySolverCpu>(device, resources.viscosity));
    case StageId::kProjection:
      return std::make_unique<Projection<D>>(
          scene, keepSolver<CudaMgpcg, cpu::MgpcgSolverCpu>(device, resources.poisson));
  }
  throw std::logic_error(std::string("stage \"") + stageName(id) + "\" has no implementation");
}

}  // namespace

template <int D>
void addPlannedStages(Simulation<D>& sim, const Scene& scene, Device device,
                      StageResources& resources) {
  for (const PlannedStage& planned : planStages(scene))
    sim.addStage(makeStage<D>(planned.id, scene, device, resources));
}

std::size_t deviceBytesHeld(const StageResources& resources, Device device) {
  std::size_t bytes = resources.poisson ? resources.poisson->deviceBytes() : 0;
  if (resources.viscosity) bytes += resources.viscosity->deviceBytes();
#ifdef BUBBLESIM_HAVE_CUDA
  if (device == Device::kCuda) bytes += cuda::defaultAdvectionWorkspace().deviceBytes();
#endif
  (void)device;
  return bytes;
}

template <int D>
Pipeline<D>::Pipeline(const Scene& scene, Device device)
    : simulation(scene, makeInitialState<D>(scene)) {
  addPlannedStages(simulation, scene, device, resources);
}

template void addPlannedStages<2>(Simulation<2>&, const Scene&, Device, StageResources&);
template void addPlannedStages<3>(Simulation<3>&, const Scene&, Device, StageResources&);
template struct Pipeline<2>;
template struct Pipeline<3>;

}  // namespace bubblesim
