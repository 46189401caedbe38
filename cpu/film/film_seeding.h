// \brief The film's first particles (docs/method.md §6, "Film particles"): a jittered lattice of
// spacing s (the scene's spacing in cells) over the grid; every lattice point within s/2 of an
// interface (|ψ| < s/2, cpu/film/interface_projection.h) is projected onto it. A slab of
// thickness s holds 1/s^(D−1) points per unit of interface, the spacing's density. The points
// are then evened out by 40 steps towards the balance of a uniform surface pressure (the
// purpose of the paper's redistribution, appendix C eq. 4; cpu/film/film_flow.h), and each
// particle's volume and surfactant are η₀A and Γ₀A with its area A on the film
// (cpu/film/surface_sph.h): the film starts at η₀ and Γ₀ everywhere. The jitter is drawn per
// lattice point from the scene seed (core/sim/seeded_draw.h): the same particles for any thread
// count.
#pragma once

#include <cstdint>

#include "core/particles/film_particles.h"
#include "core/regions/interface_state.h"
#include "core/scene/scene.h"
#include "cpu/film/surface_sph.h"

namespace bubblesim::cpu {

template <int D>
FilmParticles<D> seedFilm(const InterfaceState<D>& interfaces, const Grid<D>& grid,
                          const InterfacialFlowSpec& spec, std::uint64_t seed);

// The film's neighbours, areas and kernel on its particles as they are, support
// kFilmSupportSpacings spacings (cpu/film/surface_sph.h). The film uses no operator's weights
// (its force is pressureForces), so they are the cheapest kind's, kSph.
template <int D>
SurfaceSph<D> filmOperators(const FilmParticles<D>& film, double spacing);

// A, η = V/A and Γ = c/A of every particle, A = 1/δ from its neighbours on the film.
template <int D>
void updateFilmGeometry(FilmParticles<D>& film, const SurfaceSph<D>& operators);
template <int D>
void updateFilmGeometry(FilmParticles<D>& film, double spacing);

}  // namespace bubblesim::cpu
