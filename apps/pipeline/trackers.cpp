#include "apps/pipeline/trackers.h"

#include <stdexcept>
#include <string>

#include "core/regions/initial_interfaces.h"
#include "core/sim/stage_plan.h"
#include "cpu/tracking/levelset_tracker.h"
#include "cpu/tracking/mlsls_tracker.h"

namespace bubblesim {
namespace {

[[noreturn]] void notSupplied(StageId id, TrackerKind tracker) {
  throw std::logic_error(std::string("the ") + toString(tracker) + " tracker has no stage \"" +
                         stageName(id) + "\"");
}

cpu::OpenSides openSides(const Scene& scene) {
  cpu::OpenSides open{};
  for (int a = 0; a < scene.dimension; ++a)
    for (int side = 0; side < 2; ++side)
      open[a][side] = scene.boundary[a][side] == BoundaryKind::kOpen;
  return open;
}

// `tracker: "levelset"` (cpu/tracking/levelset_tracker.h).
template <int D>
std::unique_ptr<Stage<D>> levelSetStage(StageId id, const Scene& scene) {
  switch (id) {
    case StageId::kAdvectInterfaces:
      return std::make_unique<cpu::LevelSetAdvection<D>>(scene.method.advection, openSides(scene),
                                                         scene.sources);
    case StageId::kRedistance:
      return std::make_unique<cpu::LevelSetRedistance<D>>(scene.method.levelset_volume_correction);
    case StageId::kInterfaceCurvature:
      return std::make_unique<cpu::LevelSetCurvature<D>>(scene.method.levelset_curvature);
    default:
      notSupplied(id, TrackerKind::kLevelSet);
  }
}

// `tracker: "mlsls"` (cpu/tracking/mlsls_tracker.h).
template <int D>
std::unique_ptr<Stage<D>> mlslsStage(StageId id, const Scene& scene) {
  const cpu::MlslsSettings mls = cpu::MlslsSettings::fromScene(scene);
  switch (id) {
    case StageId::kAdvectInterfaces:
      return std::make_unique<cpu::ParticleAdvection<D>>(mls, [scene](int region, const Vec<D>& x) {
        return initialSignedDistance<D>(scene, region, x);
      });
    case StageId::kParticleToGrid:
      return std::make_unique<cpu::ParticleToGrid<D>>(mls);
    case StageId::kGridToParticle:
      return std::make_unique<cpu::GridToParticle<D>>(
          mls, plansStage(scene, StageId::kInterfaceCurvature));
    case StageId::kInterfaceCurvature:
      return std::make_unique<cpu::MlsCurvature<D>>(mls);
    default:
      notSupplied(id, TrackerKind::kMlsls);
  }
}

}  // namespace

template <int D>
TrackerStageFactory<D> trackerStages(TrackerKind tracker) {
  switch (tracker) {
    case TrackerKind::kLevelSet:
      return levelSetStage<D>;
    case TrackerKind::kMlsls:
      return mlslsStage<D>;
  }
  throw std::logic_error("a tracker without its stage factory");
}

template TrackerStageFactory<2> trackerStages<2>(TrackerKind);
template TrackerStageFactory<3> trackerStages<3>(TrackerKind);

}  // namespace bubblesim
