// \brief The standard multi-region level-set tracker (`tracker: "levelset"`), the baseline of the
// paper's appendix D: one narrow-band signed distance per region (RegionalLevelSet), advected with
// the grid velocity (semi-Lagrangian, or MacCormack as for u_G), redistanced by fast sweeping (Zhao
// 2005), made consistent by the overlap/vacuum projection of Losasso et al. 2006 (docs/method.md
// §4), which also rebuilds χ_G and φ_G; curvature ∇·(∇φ/|∇φ|) by central differences at interface
// faces.
#pragma once

#include <array>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/flow/flow_views.h"
#include "core/scene/scene.h"
#include "core/sim/stage.h"

namespace bubblesim::cpu {

// Which sides of the box are open: open[axis][0] the low side, [1] the high side.
using OpenSides = std::array<std::array<bool, 2>, 3>;

// Stage "advect_interfaces": φ_i(x) <- φ_i(x - Δt u) with a midpoint (RK2) backtrace; each box
// follows its region (shrunk to the band, grown by the step's motion). Through an open side the
// ambient flows in: the ghost beyond it holds +band for the regions, −band for the ambient, and a
// backtrace past the last cell centre blends towards it (elsewhere the sampling clamps at the
// domain's sides).
template <int D>
class LevelSetAdvection : public Stage<D> {
 public:
  // `sources`: their nozzles' cells take in their liquid, not the ambient.
  explicit LevelSetAdvection(AdvectionScheme scheme, OpenSides open = {},
                             std::vector<SourceSpec> sources = {})
      : scheme_(scheme), open_(open), sources_(std::move(sources)) {}
  std::string name() const override { return "advect_interfaces"; }
  void run(SimState<D>& state, double dt) override;

 private:
  // The inflow through open sides into region id's level set after its step.
  void letTheAmbientIn(SimState<D>& state, std::size_t id, int margin, double cfl) const;

  AdvectionScheme scheme_;
  OpenSides open_;
  std::vector<SourceSpec> sources_;
};

// Stage "redistance": fast sweeping in each band, then the overlap/vacuum projection, χ_G, φ_G.
// With `volume_correction`, each region's φ_i (the ambient's aside) is then shifted by the one
// amount that brings it to its rest volume (restVolumeShift), alternating with the projection.
template <int D>
class LevelSetRedistance : public Stage<D> {
 public:
  explicit LevelSetRedistance(bool volume_correction) : volume_correction_(volume_correction) {}
  std::string name() const override { return "redistance"; }
  void run(SimState<D>& state, double dt) override;
  std::map<std::string, double> diagnostics() const override { return diagnostics_; }

 private:
  bool volume_correction_;
  std::map<std::string, double> diagnostics_;
};

// Stage "interface_curvature": fills SimState::interface_curvature.
template <int D>
class LevelSetCurvature : public Stage<D> {
 public:
  explicit LevelSetCurvature(
      LevelSetCurvatureScheme scheme = LevelSetCurvatureScheme::kCentralDifferences)
      : scheme_(scheme) {}
  std::string name() const override { return "interface_curvature"; }
  bool changesRegionLevelSets() const override { return false; }
  void run(SimState<D>& state, double dt) override;

 private:
  LevelSetCurvatureScheme scheme_;
};

// The building blocks, exposed for tests.
template <int D>
void redistance(RegionalLevelSet<D>& phi, const Grid<D>& grid);
template <int D>
void projectOverlapsAndRebuild(InterfaceState<D>& interfaces);
// Mean curvature (sum of principal curvatures) of φ at cell c by central differences,
// clamped to ±1/dx.
template <int D>
double levelSetCurvature(const RegionalLevelSet<D>& phi, const Grid<D>& grid, const Index<D>& c);
template <int D>
void computeInterfaceCurvature(SimState<D>& state, LevelSetCurvatureScheme scheme);

}  // namespace bubblesim::cpu
