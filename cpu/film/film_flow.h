// \brief The film's own tangential flow on the film particles (the paper's appendix C.2 eq. 6,
// after MELP; docs/method.md §6, "Film flow"): the Marangoni and gravity accelerations
//   Du⊤/Dt = −(2R̄T/(ρη)) ∇_sΓ + P g,
// with the surface tension γ = γ₀ − R̄TΓ of the film's two faces pulling towards low Γ, and the
// continuity equations Dη/Dt = −η∇_s·u⊤, DΓ/Dt = −Γ∇_s·u⊤ kept by the particles themselves
// (each keeps V and c while its area A follows the particles' spacing). The paper solves the
// surfactant implicitly (its eq. 5); this step is explicit, within the film's own wave limit
// (filmTimeStepLimit). P g is gravity along the film. The Marangoni term is the symmetric SPH
// force of the surface pressure 2R̄TΓ (pressureForces).
#pragma once

#include <vector>

#include "core/particles/film_particles.h"
#include "core/sim/stage.h"
#include "cpu/film/surface_sph.h"

namespace bubblesim::cpu {

template <int D>
struct FilmFlowConstants {
  double rt = 0.0;       // R̄T, J/mol
  double density = 0.0;  // ρ of the film's liquid, kg/m³
  Vec<D> gravity = Vec<D>::Zero();
};

// The symmetric SPH force of a surface pressure, F_i = −Σ_j (q_i + q_j)∇W_ij with q = πA²: the
// derivative of an energy whose change with A_i is −π_i (A_i = 1/δ_i), so it conserves momentum
// and energy, where the least-squares gradient of Γ, not such a derivative, lets
// particle-scale noise grow. F_i/(ρV_i) tends to −∇π/(ρη).
template <int D>
std::vector<Vec<D>> pressureForces(const SurfaceSph<D>& operators, const std::vector<double>& q);

// u⊤ ← P(u⊤ + dt(F_i/(ρV_i) + P g)) on every particle with the Marangoni force of the film's
// surface pressure π = 2R̄TΓ (its two faces, γ = γ₀ − R̄TΓ each; pressureForces), from its
// current geometry (updateFilmGeometry) and the operators it was taken with (filmOperators).
template <int D>
void accelerateFilm(FilmParticles<D>& film, const SurfaceSph<D>& operators,
                    const FilmFlowConstants<D>& constants, double dt);

// The film's limit: half a spacing per substep for its fastest signal, the Marangoni wave
// c = sqrt(2R̄TΓ/(ρη)) plus the particle's own speed |u⊤|, and at most sqrt(s/|g|), in which
// gravity takes a particle from rest half a spacing.
template <int D>
TimeStepLimit filmTimeStepLimit(const FilmParticles<D>& film, double spacing,
                                const FilmFlowConstants<D>& constants);

}  // namespace bubblesim::cpu
