// \brief The pipeline's stages, in one table (docs/architecture.md "The step"): each stage's id,
// its name in the run report and when a scene needs it, with the reason ("model only what a scene
// requires": a stage the scene does not need is never constructed, allocated or timed), and each
// tracker's stages. Backend-free: apps/pipeline/stage_factory.cpp builds the implementations.
#pragma once

#include <string>
#include <vector>

#include "core/scene/scene.h"

namespace bubblesim {

// In pipeline order (docs/method.md §5).
enum class StageId {
  kLiquidSources,
  kPrescribedVelocity,
  kAdvectInterfaces,
  kRedistance,
  kParticleToGrid,
  kGridToParticle,
  kTopology,
  kEmitBubbles,
  kInterfacialFlow,
  kInterfaceCurvature,
  kAdvectVelocity,
  kViscosity,
  kProjection,
};

// As in the run report's "stages" ("advect_velocity", ...).
const char* stageName(StageId id);

struct PlannedStage {
  StageId id;
  std::string name;    // stageName(id)
  std::string reason;  // why the scene needs it
};

// In pipeline order; the application builds exactly these stages.
std::vector<PlannedStage> planStages(const Scene& scene);
bool plansStage(const Scene& scene, StageId id);

}  // namespace bubblesim
