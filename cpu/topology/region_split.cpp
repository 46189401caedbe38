#include "cpu/topology/region_split.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace bubblesim::cpu {
namespace {

// For every stored cell of φ_i, the piece (index into `pieces`) it belongs to: the pieces' own
// cells, then each cell within the band (φ_i < band) by a breadth-first walk from them, so that
// a cell goes to the piece fewest face steps away; -1 for the rest.
template <int D>
std::vector<int> nearestPiece(const RegionalLevelSet<D>& phi, const Grid<D>& grid,
                              const RegionComponents& components,
                              const std::vector<std::int32_t>& pieces) {
  std::vector<int> index_of(components.region.size(), -1);
  for (std::size_t k = 0; k < pieces.size(); ++k)
    index_of[static_cast<std::size_t>(pieces[k])] = static_cast<int>(k);
  std::vector<int> owner(phi.storedCells(), -1);
  std::vector<std::size_t> queue;
  for (std::size_t n = 0; n < phi.storedCells(); ++n) {
    const std::int32_t label = components.label[grid.cellLinear(phi.cellAt(n))];
    if (label >= 0 && index_of[static_cast<std::size_t>(label)] >= 0) {
      owner[n] = index_of[static_cast<std::size_t>(label)];
      queue.push_back(n);
    }
  }
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const Index<D> c = phi.cellAt(queue[head]);
    for (int a = 0; a < D; ++a)
      for (int step : {-1, 1}) {
        Index<D> m = c;
        m[a] += step;
        if (!phi.inBox(m)) continue;
        const std::size_t s = phi.storedIndex(m);
        if (owner[s] >= 0 || !(phi.data()[s] < phi.band())) continue;
        owner[s] = owner[queue[head]];
        queue.push_back(s);
      }
  }
  return owner;
}

// The cells of φ that `owner` gives to piece q become +band (outside).
template <int D>
void clearPiece(RegionalLevelSet<D>& phi, const std::vector<int>& owner, int q) {
  for (std::size_t n = 0; n < owner.size(); ++n)
    if (owner[n] == q) phi.setStored(n, phi.band());
}

// A level set over the cells of φ that `owner` gives to piece q (within the band), one cell of
// margin around them; then those cells of φ are cleared.
template <int D>
RegionalLevelSet<D> takePiece(RegionalLevelSet<D>& phi, const Grid<D>& grid,
                              const std::vector<int>& owner, int q) {
  Index<D> lo = grid.resolution(), hi = Index<D>::Zero();
  for (std::size_t n = 0; n < owner.size(); ++n)
    if (owner[n] == q && phi.data()[n] < phi.band()) {
      const Index<D> c = phi.cellAt(n);
      lo = lo.cwiseMin(c);
      hi = hi.cwiseMax(c + Index<D>::Ones());
    }
  RegionalLevelSet<D> piece(grid, lo - Index<D>::Ones(), hi + Index<D>::Ones(), phi.band());
  for (std::size_t n = 0; n < owner.size(); ++n)
    if (owner[n] == q && phi.data()[n] < phi.band()) piece.set(phi.cellAt(n), phi.data()[n]);
  clearPiece(phi, owner, q);
  return piece;
}

// The piece each particle sits in (0, the kept piece, where its cell has no owner).
template <int D>
std::vector<int> particlePieces(const ParticleSet<D>& particles, const RegionalLevelSet<D>& phi,
                                const Grid<D>& grid, const std::vector<int>& owner) {
  std::vector<int> piece(particles.size(), 0);
  for (std::size_t p = 0; p < particles.size(); ++p) {
    const Index<D> c = grid.cellContaining(particles.position[p]);
    if (phi.inBox(c)) piece[p] = std::max(0, owner[phi.storedIndex(c)]);
  }
  return piece;
}

// Removes every other region's particles within one cell of the removed fragment q (they
// sampled the fragment's boundary from outside).
template <int D>
void removeParticlesAround(SimState<D>& state, int id, const RegionalLevelSet<D>& phi,
                           const std::vector<int>& owner, int q) {
  const double dx = state.grid.dx();
  for (std::size_t other = 0; other < state.particles.size(); ++other) {
    if (static_cast<int>(other) == id) continue;
    ParticleSet<D>& set = state.particles[other];
    std::vector<char> keep(set.size(), 1);
    for (std::size_t p = 0; p < set.size(); ++p) {
      const Index<D> c = state.grid.cellContaining(set.position[p]);
      if (!phi.inBox(c)) continue;
      const std::size_t s = phi.storedIndex(c);
      keep[p] = owner[s] == q && phi.data()[s] < dx ? 0 : 1;
    }
    set.keep(keep);
  }
}

}  // namespace

template <int D>
void splitRegion(SimState<D>& state, int id, const RegionComponents& components,
                 const std::vector<std::int32_t>& pieces, int min_fragment_cells,
                 std::vector<TopologyEvent>& events) {
  InterfaceState<D>& in = state.interfaces;
  const Grid<D>& grid = state.grid;
  const double dx = grid.dx();
  RegionalLevelSet<D>& phi = in.phi[static_cast<std::size_t>(id)];
  const std::vector<int> owner = nearestPiece(phi, grid, components, pieces);
  std::vector<double> volume(pieces.size(), 0.0);
  for (std::size_t n = 0; n < owner.size(); ++n)
    if (owner[n] >= 0)
      volume[static_cast<std::size_t>(owner[n])] +=
          heavisideRamp(phi.data()[n], dx) * std::pow(dx, D);
  auto fragment = [&](std::size_t q) {
    return q > 0 && components.cells[static_cast<std::size_t>(pieces[q])] <
                        static_cast<std::size_t>(min_fragment_cells);
  };
  double kept_volume = 0.0;
  for (std::size_t q = 0; q < pieces.size(); ++q) kept_volume += fragment(q) ? 0.0 : volume[q];

  const bool tracked = state.particles.size() > static_cast<std::size_t>(id);
  std::vector<int> particle_piece;
  if (tracked)
    particle_piece =
        particlePieces(state.particles[static_cast<std::size_t>(id)], phi, grid, owner);

  TopologyEvent split{TopologyKind::kSplit, state.time, {id}, {volume[0]}, "pinched off"};
  std::vector<RegionalLevelSet<D>> new_phi;
  std::vector<ParticleSet<D>> new_particles;
  const double rest = in.table[id].rest_volume;
  for (std::size_t q = 1; q < pieces.size(); ++q) {
    if (fragment(q)) {
      const std::size_t cells = components.cells[static_cast<std::size_t>(pieces[q])];
      events.push_back({TopologyKind::kRemove,
                        state.time,
                        {id},
                        {volume[q]},
                        "a piece of " + std::to_string(cells) + (cells == 1 ? " cell" : " cells") +
                            ", fewer than /method/topology/min_fragment_cells"});
      if (tracked) removeParticlesAround(state, id, phi, owner, static_cast<int>(q));
      clearPiece(phi, owner, static_cast<int>(q));
      continue;
    }
    new_phi.push_back(takePiece(phi, grid, owner, static_cast<int>(q)));
    split.regions.push_back(in.table.addChild(id));
    split.volumes.push_back(volume[q]);
    in.table[split.regions.back()].rest_volume =
        kept_volume > 0 ? rest * volume[q] / kept_volume : 0.0;
    if (tracked) new_particles.emplace_back();
  }
  if (tracked) {
    // Each particle to its piece's set; a removed fragment's particles go with it.
    ParticleSet<D>& own = state.particles[static_cast<std::size_t>(id)];
    std::vector<int> slot(pieces.size(), -1);
    for (std::size_t q = 1, next = 0; q < pieces.size(); ++q)
      if (!fragment(q)) slot[q] = static_cast<int>(next++);
    std::vector<char> keep(own.size(), 1);
    for (std::size_t p = 0; p < own.size(); ++p) {
      const std::size_t q = static_cast<std::size_t>(particle_piece[p]);
      if (q == 0) continue;
      keep[p] = 0;
      if (slot[q] >= 0)
        new_particles[static_cast<std::size_t>(slot[q])].add(own.position[p], own.normal[p]);
    }
    own.keep(keep);
  }
  in.table[id].rest_volume = kept_volume > 0 ? rest * volume[0] / kept_volume : rest;
  for (RegionalLevelSet<D>& p : new_phi) in.phi.push_back(std::move(p));
  for (ParticleSet<D>& p : new_particles) state.particles.push_back(std::move(p));
  if (split.regions.size() > 1) events.push_back(std::move(split));
}

template void splitRegion<2>(SimState<2>&, int, const RegionComponents&,
                             const std::vector<std::int32_t>&, int, std::vector<TopologyEvent>&);
template void splitRegion<3>(SimState<3>&, int, const RegionComponents&,
                             const std::vector<std::int32_t>&, int, std::vector<TopologyEvent>&);

}  // namespace bubblesim::cpu
