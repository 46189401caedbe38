// \brief The film particles L of the interfacial flow (the paper's appendix C.1; docs/method.md
// §6): points on the interfaces, each carrying a liquid volume V and a surfactant amount c that
// only a rupture or a transfer would change, the film's tangential velocity u⊤, and a stable id.
// Thickness η = V/A and concentration Γ = c/A follow from the particle's area A on the film
// (cpu/film/surface_sph.h) after every move. Structure of arrays.
#pragma once

#include <cstdint>
#include <vector>

#include "core/grid/grid.h"
#include "core/particles/particle_set.h"

namespace bubblesim {

template <int D>
struct FilmParticles {
  std::vector<Vec<D>> position;
  std::vector<Vec<D>> normal;      // unit, from the region of lower φ towards the other
  std::vector<Vec<D>> velocity;    // u⊤, the film's own tangential velocity (m/s)
  std::vector<double> volume;      // V: m³ (3D), m² (2D)
  std::vector<double> surfactant;  // c: mol (3D), mol/m (2D, per unit depth)
  std::vector<std::int64_t> id;
  // Derived after each move (and saved with the rest, for the next substep's limit): the area
  // A (m², 2D: m), η = V/A (m) and Γ = c/A (mol/m²).
  std::vector<double> area, thickness, concentration;
  std::int64_t next_id = 0;

  std::size_t size() const { return position.size(); }
  bool empty() const { return position.empty(); }
  std::size_t bytes() const {
    return position.capacity() * 3 * sizeof(Vec<D>) + id.capacity() * sizeof(std::int64_t) +
           volume.capacity() * 5 * sizeof(double);
  }
  // Keeps the particles whose flag is true, in order (the derived arrays are rebuilt after).
  void keep(const std::vector<char>& flags) {
    keepFlagged(position, flags);
    keepFlagged(normal, flags);
    keepFlagged(velocity, flags);
    keepFlagged(volume, flags);
    keepFlagged(surfactant, flags);
    keepFlagged(id, flags);
    area.clear();
    thickness.clear();
    concentration.clear();
  }
};

}  // namespace bubblesim
