// \brief Everything that evolves during a run: interfaces (χ_G, φ_G, φ_i), the MLSLS particles,
// the MAC velocity u_G, the simulated time and the number of completed frames and substeps.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/grid/mac_field.h"
#include "core/particles/film_particles.h"
#include "core/particles/particle_set.h"
#include "core/regions/face_density.h"
#include "core/regions/interface_state.h"
#include "core/regions/topology_event.h"

namespace bubblesim {

// A particle's projection onto its own MLS fit (normal, signed distance) and the fit's
// circle-consistent curvature there (docs/method.md §5); `valid` false where none was fitted.
template <int D>
struct OwnFit {
  Vec<D> normal = Vec<D>::Zero();
  double distance = 0.0, curvature = 0.0;
  bool valid = false;
};

template <int D>
struct SimState {
  Grid<D> grid;
  InterfaceState<D> interfaces;
  MacField<D> velocity;
  // Per interface face (cells of different regions): curvature of the high-side region at x_θ,
  // averaged with minus the low side's (docs/method.md §5). 0 on other faces. Filled by the
  // tracker.
  MacField<D> interface_curvature;
  // MLSLS particles E_i, particles[id] for region id (empty with the levelset tracker).
  std::vector<ParticleSet<D>> particles;
  // particle_curvature[id][p]: the mean curvature of particle p's circle-consistent MLS fit, as
  // grid_to_particle fitted it in substep particle_curvature_substep (NaN for the particles it
  // added); the curvature stage of that substep reuses it instead of fitting again. Not saved:
  // every substep rebuilds it before its use.
  std::vector<std::vector<double>> particle_curvature;
  std::int64_t particle_curvature_substep = -1;
  // particle_own_fit[id][p]: particle p's own fit as particle_to_grid made it in substep
  // particle_own_fit_substep (for the particles closest to a band cell; invalid for the rest).
  // grid_to_particle of that substep takes it instead of fitting again: the same positions,
  // normals and neighbours make the same fit (the default scene: bit-identical frames). Not
  // saved, like particle_curvature.
  std::vector<std::vector<OwnFit<D>>> particle_own_fit;
  std::int64_t particle_own_fit_substep = -1;
  // The film particles L (only with /interfacial_flow; cpu/film/interfacial_flow.h).
  FilmParticles<D> film;
  double time = 0.0;
  int frame = 0;             // completed frames; frame f ends at time f / fps
  std::int64_t substep = 0;  // completed substeps since the start (keys reseeding draws)

  // ρ_f on every face (core/regions/face_density.h) as of substep face_density_substep: built
  // by faceDensities() for the first flow stage of a substep that asks (the trackers have moved
  // the interfaces by then, and no later stage of the substep moves them), reused by the rest.
  std::array<std::vector<double>, 3> face_density;
  std::int64_t face_density_substep = -1;

  // The topology events of the frame being advanced (the topology stage appends them; the
  // Simulation hands them to the frame's FrameStats). Empty at a frame boundary, so not saved.
  std::vector<TopologyEvent> topology_events;
};

// The face densities of component `axis` for the current substep, built once per substep.
template <int D>
const std::vector<double>& faceDensities(SimState<D>& state, int axis) {
  if (state.face_density_substep != state.substep) {
    for (int a = 0; a < D; ++a)
      fillFaceDensity(state.interfaces, state.grid, a,
                      state.face_density[static_cast<std::size_t>(a)]);
    state.face_density_substep = state.substep;
  }
  return state.face_density[static_cast<std::size_t>(axis)];
}

}  // namespace bubblesim
