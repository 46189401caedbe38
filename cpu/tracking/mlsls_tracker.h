// \brief The MLSLS tracker (`tracker: "mlsls"`, Wang et al. 2025 §4.2 and appendices A–B): one
// MLS particle set E_i per region sampling ∂Ω_i; per substep the particles are advected with
// u_G (SSP-RK3, normals by Dn/Dt = −(∇u)ᵀn), each φ_i is rebuilt in its narrow band from the
// MLS fits of its particles (Algorithm 1: closest particle, local fit, Newton projection, projected
// point adjustment), the Losasso overlap/vacuum fix gives χ_G and φ_G, and the particles are
// corrected where needed (normals from their MLS fits, reseed sparse interface cells, remove
// crowded particles; they are not projected onto the grid's φ_i = 0, see grid_to_particle.cpp). The
// projection's curvature at x_θ is, per region, the mean of the circle-consistent MLS curvatures
// of its particles within Δx (mls_curvature.cpp; docs/method.md §5), from the same fits that gave
// the particles their normals.
#pragma once

#include <functional>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/flow/flow_views.h"
#include "core/particles/neighbour_grid.h"
#include "core/particles/particle_set.h"
#include "core/scene/scene.h"
#include "core/sim/stage.h"

namespace bubblesim::cpu {

// The scene's MLSLS parameters (MethodSpec, docs/method.md §3–4) and seed. Default-constructed:
// the defaults of core/scene/parameters.h for a 2D scene.
struct MlslsSettings {
  int particles_per_cell = defaultParticlesPerCell(2);                          // n_seed
  double mls_radius = param::kMlsRadius.number;                                 // r_MLS in cells
  double removal_radius = defaultRemovalRadius(defaultParticlesPerCell(2), 2);  // r_RM, cells
  std::uint64_t seed = static_cast<std::uint64_t>(param::kSeed.number);  // reseeding draws on it
  int min_neighbours = static_cast<int>(param::kMinNeighbours.number);   // spray rule
  double max_surface_offset = defaultMaxSurfaceOffset(2);                // cells; 0: off
  bool volume_correction = param::kVolumeCorrection.number != 0.0;       // particles held at V0

  static MlslsSettings fromScene(const Scene& scene);
};

// What every MLSLS stage carries: the tracker's settings and the figures of its last run().
template <int D>
class MlslsStage : public Stage<D> {
 public:
  explicit MlslsStage(MlslsSettings settings) : settings_(settings) {}
  std::map<std::string, double> diagnostics() const override { return diagnostics_; }

 protected:
  MlslsSettings settings_;
  std::map<std::string, double> diagnostics_;
};

// Stage "advect_interfaces": x ← x + Δt u_G(x) by SSP-RK3, n ← n − Δt (∇u)ᵀn, renormalised.
// Seeds E_i on the initial interfaces when the stage is added: on the grid's φ_i, then, given
// the scene's exact distance of each non-ambient region (id ≥ 1), moved onto it
// (snapToExactSurface); the ambient's particles onto the nearest of the regions that χ_G holds
// around them (so the cost does not grow with the number of regions).
template <int D>
using ExactDistance = std::function<double(int region, const Vec<D>& x)>;

template <int D>
class ParticleAdvection : public MlslsStage<D> {
 public:
  explicit ParticleAdvection(MlslsSettings settings, ExactDistance<D> exact = {})
      : MlslsStage<D>(settings), exact_(std::move(exact)) {}
  std::string name() const override { return "advect_interfaces"; }
  bool changesRegionLevelSets() const override { return false; }  // particles only
  void initialize(SimState<D>& state) override;
  void run(SimState<D>& state, double dt) override;

 private:
  void snapOntoExactShapes(SimState<D>& state, int id) const;
  ExactDistance<D> exact_;
};

// Stage "particle_to_grid": appendix B for every region, then the overlap/vacuum fix, χ_G, φ_G.
template <int D>
class ParticleToGrid : public MlslsStage<D> {
 public:
  using MlslsStage<D>::MlslsStage;
  std::string name() const override { return "particle_to_grid"; }
  void run(SimState<D>& state, double dt) override;
};

// Stage "grid_to_particle": MLS normals, reseed, remove (E_i stays where advection put it).
// With `fit_curvatures` (the scene has the MLS curvature stage) the same fits give each
// particle's circle-consistent curvature (SimState::particle_curvature).
template <int D>
class GridToParticle : public MlslsStage<D> {
 public:
  GridToParticle(MlslsSettings settings, bool fit_curvatures)
      : MlslsStage<D>(settings), fit_curvatures_(fit_curvatures) {}
  std::string name() const override { return "grid_to_particle"; }
  bool changesRegionLevelSets() const override { return false; }  // particles only
  void run(SimState<D>& state, double dt) override;

 private:
  bool fit_curvatures_;
};

// Stage "interface_curvature": κ at each interface face from both regions' particles: the mean
// of their circle-consistent MLS curvatures within Δx of x_θ (mls_curvature.cpp).
template <int D>
class MlsCurvature : public MlslsStage<D> {
 public:
  using MlslsStage<D>::MlslsStage;
  std::string name() const override { return "interface_curvature"; }
  bool changesRegionLevelSets() const override { return false; }
  void run(SimState<D>& state, double dt) override;
};

// The building blocks, exposed for tests and benchmarks.

// n_seed particles in every cell with |φ_i| < Δx, projected onto φ_i = 0 (cells in order; the
// positions depend only on the seed, the region, the cell and `draw`).
template <int D>
ParticleSet<D> seedParticles(const RegionalLevelSet<D>& phi, const Grid<D>& grid,
                             const MlslsSettings& settings, int region, std::uint64_t draw);

// Appends n_seed particles for each of `cells` (the reseeding of grid-to-particle).
template <int D>
void appendSeeds(const RegionalLevelSet<D>& phi, const Grid<D>& grid, const MlslsSettings& settings,
                 int region, std::uint64_t draw, const std::vector<Index<D>>& cells,
                 ParticleSet<D>& out);

// Moves each particle onto the zero of `distance` (its exact signed distance: Newton steps with
// a central-difference gradient) and takes its normal from that gradient. Seeds projected onto
// the Catmull-Rom interpolant of the sampled φ lie off the exact surface by ~Δx⁴/R³, the error
// that dominates the MLS curvature at large R/Δx (docs/validation.md, curvature of a circle).
// A particle stays where it is when Newton does not converge, moves more than Δx/4 or turns
// its normal by more than 60° (creases of unions and differences). Returns the particles moved.
template <int D>
std::size_t snapToExactSurface(
    const std::function<double(std::size_t particle, const Vec<D>& x)>& distance, double dx,
    ParticleSet<D>& particles);

// Moves x onto the zero level of φ (Catmull-Rom interpolation, Newton steps); false when it
// does not get there (no interface within the band).
template <int D>
bool projectOntoLevelSet(const RegionalLevelSet<D>& phi, const Grid<D>& grid, Vec<D>& x,
                         Vec<D>& normal);

// How far the interface can have moved this substep: the velocity that carried the particles
// and the substep. Given to the reconstruction, it keeps each band cell on its previous side
// unless the zero level can have passed it (see reconstructLevelSet).
struct InterfaceTravel {
  ConstMacView velocity;
  double dt = 0.0;
};

// Appendix B: φ_i from E_i in the band r_CP around the particles (box: the particles' bounds
// grown by r_CP; the whole grid for `whole_grid`), ±band elsewhere with the sign of `previous`
// (φ_i before the substep). With `travel`, a band cell whose side disagrees with `previous`
// keeps the previous side where |previous| > 0.5Δx + |u(x_c)|Δt: the particles moved with u, so
// the zero level cannot have passed such a cell, and the flip is a sign read from a distant
// particle's normal past the end of a surface (a thin sheet's edge, a tip). Left alone, the
// overlap fix turns two such "inside" claims into a new zero level that reseeding fills with
// particles: bubbles grew by new pieces beside them (docs/validation.md, extremes). Returns
// the number of fits that fell back below quadratic. With `own`, each fitted particle's
// projection onto its own fit (SimState::particle_own_fit), one entry per particle.
template <int D>
std::size_t reconstructLevelSet(const ParticleSet<D>& particles, const Grid<D>& grid, float band,
                                const MlslsSettings& settings, bool whole_grid,
                                const RegionalLevelSet<D>& previous, RegionalLevelSet<D>& phi,
                                const InterfaceTravel* travel = nullptr,
                                std::vector<OwnFit<D>>* own = nullptr);

// Grid-to-particle for one region: normals from the particles' MLS fits, reseeding, removal;
// with `curvature`, each surviving particle's circle-consistent curvature from the same fit
// (NaN for the reseeded ones), in the particles' final order. `known` (one entry per particle,
// from reconstructLevelSet's `own` on the same particles) spares the fits it holds.
struct CorrectionCounts {
  std::size_t reseeded_cells = 0, removed = 0;
  std::size_t spray_removed = 0;  // particles of too few same-facing neighbours (the spray rule)
  std::size_t off_surface_removed = 0;  // farther than max_surface_offset from their own fit
};
template <int D>
CorrectionCounts correctParticles(const RegionalLevelSet<D>& phi, const Grid<D>& grid,
                                  const MlslsSettings& settings, int region, std::uint64_t draw,
                                  ParticleSet<D>& particles,
                                  std::vector<double>* curvature = nullptr,
                                  const std::vector<OwnFit<D>>* known = nullptr);

}  // namespace bubblesim::cpu
