#include "cpu/topology/region_merge.h"

#include <algorithm>
#include <set>

#include "core/regions/interface_state.h"
#include "cpu/topology/region_components.h"
#include "cpu/tracking/level_set_sampling.h"

namespace bubblesim::cpu {
namespace {

// The particles of `set` that do not lie within one cell of the region `other` describes.
template <int D>
std::vector<char> awayFrom(const ParticleSet<D>& set, const RegionalLevelSet<D>& other,
                           const Grid<D>& grid) {
  std::vector<char> keep(set.size(), 1);
  Vec<D> gradient;
  for (std::size_t p = 0; p < set.size(); ++p)
    keep[p] = sampleLevelSet(other, grid, set.position[p], gradient) >= grid.dx() ? 1 : 0;
  return keep;
}

}  // namespace

template <int D>
TopologyEvent mergeRegions(SimState<D>& state, int kept, int absorbed, std::string reason) {
  InterfaceState<D>& in = state.interfaces;
  const Grid<D>& grid = state.grid;
  const double dx = grid.dx();
  RegionalLevelSet<D>& a = in.phi[static_cast<std::size_t>(kept)];
  RegionalLevelSet<D>& b = in.phi[static_cast<std::size_t>(absorbed)];
  TopologyEvent event{TopologyKind::kMerge,
                      state.time,
                      {kept, absorbed},
                      {enclosedVolume(a, grid), enclosedVolume(b, grid)},
                      std::move(reason)};

  if (state.particles.size() > static_cast<std::size_t>(std::max(kept, absorbed))) {
    ParticleSet<D>& pa = state.particles[static_cast<std::size_t>(kept)];
    ParticleSet<D>& pb = state.particles[static_cast<std::size_t>(absorbed)];
    const std::vector<char> keep_a = awayFrom(pa, b, grid);
    const std::vector<char> keep_b = awayFrom(pb, a, grid);
    pa.keep(keep_a);
    pb.keep(keep_b);
    pa.position.insert(pa.position.end(), pb.position.begin(), pb.position.end());
    pa.normal.insert(pa.normal.end(), pb.normal.begin(), pb.normal.end());
    pb.clear();
  }

  RegionalLevelSet<D> merged(grid, a.lo().cwiseMin(b.lo()), a.hi().cwiseMax(b.hi()), a.band());
  const float half_cell = static_cast<float>(0.5 * dx);
  merged.forEachCell([&](const Index<D>& c) {
    const float va = a.value(c), vb = b.value(c);
    merged.set(c, std::min({va, vb, 0.5f * (va + vb) - half_cell}));
  });
  a = std::move(merged);
  b = RegionalLevelSet<D>(grid, Index<D>::Zero(), Index<D>::Zero(), b.band());
  in.table[kept].rest_volume += in.table[absorbed].rest_volume;
  in.table[absorbed].rest_volume = 0.0;
  in.table[absorbed].merged_into = kept;
  return event;
}

template <int D>
std::vector<std::pair<int, int>> touchingLiquids(const InterfaceState<D>& interfaces) {
  const Grid<D>& grid = interfaces.chi.grid();
  const RegionTable& table = interfaces.table;
  std::set<std::pair<int, int>> pairs;
  for (std::size_t n = 0; n < grid.cellCount(); ++n) {
    const int r = interfaces.chi[n];
    if (table[r].kind != PhaseKind::kLiquid) continue;
    forEachFaceNeighbour<D>(grid, grid.cellFromLinear(n), [&](std::size_t m) {
      const int s = interfaces.chi[m];
      if (s > r && table[s].phase == table[r].phase) pairs.insert({r, s});
    });
  }
  return {pairs.begin(), pairs.end()};
}

template TopologyEvent mergeRegions<2>(SimState<2>&, int, int, std::string);
template TopologyEvent mergeRegions<3>(SimState<3>&, int, int, std::string);
template std::vector<std::pair<int, int>> touchingLiquids<2>(const InterfaceState<2>&);
template std::vector<std::pair<int, int>> touchingLiquids<3>(const InterfaceState<3>&);

}  // namespace bubblesim::cpu
