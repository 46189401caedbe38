#include "cpu/sources/bubble_insertion.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include "core/sim/seeded_draw.h"

namespace bubblesim::cpu {
namespace {

// Marks the emitters' draws apart from every other keyed draw of a run.
constexpr std::uint64_t kEmitterDrawKey = 0x656d6974746572ull;  // "emitter"

// The cells of the box around the ball (centre, reach), clamped to the grid.
template <int D>
void ballCellBox(const Grid<D>& grid, const Vec<D>& centre, double reach, Index<D>& lo,
                 Index<D>& hi) {
  lo = grid.cellContaining(centre - Vec<D>::Constant(reach));
  hi = grid.cellContaining(centre + Vec<D>::Constant(reach));
}

// Appends particles seeded on {φ = 0} of `phi` to `set`, moved onto the zero of `exact`.
template <int D>
void seedOnto(const RegionalLevelSet<D>& phi, const Grid<D>& grid, const MlslsSettings& settings,
              int region, std::uint64_t draw, const std::function<double(const Vec<D>&)>& exact,
              ParticleSet<D>& set) {
  ParticleSet<D> seeds = seedParticles(phi, grid, settings, region, draw);
  snapToExactSurface<D>([&](std::size_t, const Vec<D>& x) { return exact(x); }, grid.dx(), seeds);
  for (std::size_t p = 0; p < seeds.size(); ++p) set.add(seeds.position[p], seeds.normal[p]);
}

}  // namespace

template <int D>
BubbleDraw<D> drawBubble(const EmitterSpec& emitter, std::uint64_t seed, int index,
                         std::uint64_t draw) {
  std::uint64_t state =
      splitMix64(seed ^ splitMix64(kEmitterDrawKey ^ splitMix64(static_cast<std::uint64_t>(index) ^
                                                                splitMix64(draw))));
  BubbleDraw<D> bubble;
  for (int a = 0; a < D; ++a) {
    const std::size_t k = static_cast<std::size_t>(a);
    bubble.centre[a] = emitter.min[k] + unitDraw(state) * (emitter.max[k] - emitter.min[k]);
  }
  bubble.radius = emitter.radius_min + unitDraw(state) * (emitter.radius_max - emitter.radius_min);
  return bubble;
}

template <int D>
int liquidHost(const InterfaceState<D>& interfaces, const Grid<D>& grid,
               const BubbleDraw<D>& bubble) {
  const double reach = bubble.radius + kEmitterClearanceCells * grid.dx();
  const Vec<D> first = grid.origin(), last = grid.origin() + grid.size();
  for (int a = 0; a < D; ++a)
    if (bubble.centre[a] - reach < first[a] || bubble.centre[a] + reach > last[a]) return -1;
  Index<D> lo, hi;
  ballCellBox(grid, bubble.centre, reach, lo, hi);
  int host = -2;  // none seen yet
  forEachIndexInBox<D>(lo, hi, [&](const Index<D>& c) {
    if (host == -1 || (grid.cellCenter(c) - bubble.centre).norm() > reach) return;
    const int r = interfaces.chi(c);
    host = host == -2 || host == r ? r : -1;
  });
  if (host < 0 || interfaces.table[host].kind != PhaseKind::kLiquid) return -1;
  return host;
}

template <int D>
TopologyEvent insertBubble(SimState<D>& state, const EmitterSpec& emitter, int phase_index,
                           const Phase& phase, const BubbleDraw<D>& bubble, int host,
                           const MlslsSettings* particles, std::uint64_t draw) {
  InterfaceState<D>& in = state.interfaces;
  const Grid<D>& grid = state.grid;
  const double dx = grid.dx(), cell = std::pow(dx, D);
  const bool tracked = particles != nullptr && state.particles.size() == in.phi.size();
  const int id = in.table.addEmitted(emitter.name, phase_index, phase);

  Index<D> lo, hi;
  ballCellBox(grid, bubble.centre, bubble.radius + in.band + dx, lo, hi);
  RegionalLevelSet<D> phi(grid, lo, hi + Index<D>::Ones(), in.band);
  RegionalLevelSet<D>& liquid = in.phi[static_cast<std::size_t>(host)];
  double given = 0.0;  // what the liquid gives up, by the Heaviside ramp
  phi.forEachCell([&](const Index<D>& c) {
    const float d = static_cast<float>((grid.cellCenter(c) - bubble.centre).norm() - bubble.radius);
    phi.set(c, d);
    if (d < 0) in.chi(c) = id;  // the next draw's fit test sees the bubble
    if (!liquid.inBox(c)) return;
    const float before = liquid.value(c);
    liquid.set(c, std::max(before, -d));
    given += (heavisideRamp(before, dx) - heavisideRamp(liquid.value(c), dx)) * cell;
  });
  const double volume = enclosedVolume(phi, grid);
  in.table[id].rest_volume = volume;
  RegionInfo& from = in.table[host];
  from.rest_volume = std::max(0.0, from.rest_volume - given);

  if (tracked) {
    const auto outside = [&](const Vec<D>& x) {
      return (x - bubble.centre).norm() - bubble.radius;
    };
    ParticleSet<D> own;
    seedOnto<D>(phi, grid, *particles, id, draw, outside, own);
    RegionalLevelSet<D> cavity(grid, phi.lo(), phi.hi(), in.band);  // the host's side
    cavity.forEachCell([&](const Index<D>& c) { cavity.set(c, -phi.value(c)); });
    seedOnto<D>(
        cavity, grid, *particles, host, draw, [&](const Vec<D>& x) { return -outside(x); },
        state.particles[static_cast<std::size_t>(host)]);
    state.particles.push_back(std::move(own));
  }
  in.phi.push_back(std::move(phi));
  return {TopologyKind::kEmit, state.time, {id, host}, {volume, given}, emitter.pointer};
}

template BubbleDraw<2> drawBubble<2>(const EmitterSpec&, std::uint64_t, int, std::uint64_t);
template BubbleDraw<3> drawBubble<3>(const EmitterSpec&, std::uint64_t, int, std::uint64_t);
template int liquidHost<2>(const InterfaceState<2>&, const Grid<2>&, const BubbleDraw<2>&);
template int liquidHost<3>(const InterfaceState<3>&, const Grid<3>&, const BubbleDraw<3>&);
template TopologyEvent insertBubble<2>(SimState<2>&, const EmitterSpec&, int, const Phase&,
                                       const BubbleDraw<2>&, int, const MlslsSettings*,
                                       std::uint64_t);
template TopologyEvent insertBubble<3>(SimState<3>&, const EmitterSpec&, int, const Phase&,
                                       const BubbleDraw<3>&, int, const MlslsSettings*,
                                       std::uint64_t);

}  // namespace bubblesim::cpu
