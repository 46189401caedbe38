#include "cpu/sources/liquid_sources.h"

#include <algorithm>
#include <cmath>

#include "core/sim/state_bytes.h"
#include "cpu/tracking/levelset_tracker.h"

namespace bubblesim::cpu {
namespace {

// φ with its box grown to cover [lo, hi) as well (the new cells outside: +band).
template <int D>
void growBox(RegionalLevelSet<D>& phi, const Grid<D>& grid, const Index<D>& lo,
             const Index<D>& hi) {
  const Index<D> new_lo = phi.lo().cwiseMin(lo), new_hi = phi.hi().cwiseMax(hi);
  if (phi.storedCells() > 0 && new_lo == phi.lo() && new_hi == phi.hi()) return;
  RegionalLevelSet<D> grown(grid, phi.storedCells() > 0 ? new_lo : lo,
                            phi.storedCells() > 0 ? new_hi : hi, phi.band());
  phi.forEachCell([&](const Index<D>& c) { grown.set(c, phi.value(c)); });
  phi = std::move(grown);
}

// The region the source feeds: the liquid of its region's phase that holds the nozzle's middle
// cell on the wall (a falling jet that the split made a region of its own, until it lands and
// merges back), else what its region is now part of.
template <int D>
int fedRegion(const InterfaceState<D>& in, const Grid<D>& grid, const Nozzle<D>& nozzle,
              int region) {
  Vec<D> x = nozzle.centre;
  x[nozzle.axis] += nozzle.inward() * 0.5 * grid.dx();
  const int there = in.chi(grid.cellContaining(x));
  const RegionInfo& row = in.table[there];
  if (there > 0 && row.active() && row.kind == PhaseKind::kLiquid &&
      row.phase == in.table[region].phase)
    return there;
  return in.table.survivorOf(region);
}

// Removes the particles in the nozzle, near its wall included (height < depth, within a cell
// outside the wall).
template <int D>
void clearNozzleParticles(ParticleSet<D>& set, const Nozzle<D>& nozzle, double dx) {
  std::vector<char> keep(set.size(), 1);
  for (std::size_t p = 0; p < set.size(); ++p) {
    const Vec<D>& x = set.position[p];
    keep[p] = !(nozzle.height(x) < nozzle.depth && nozzle.radial(x) < nozzle.wall_radius + dx);
  }
  set.keep(keep);
}

}  // namespace

template <int D>
LiquidSources<D>::LiquidSources(const Scene& scene, std::optional<MlslsSettings> particles)
    : sources_(scene.sources),
      particles_(particles),
      added_(scene.sources.size(), 0.0),
      started_(scene.sources.size(), 0),
      pouring_(scene.sources.size(), 0),
      fed_(scene.sources.size(), 0) {}

template <int D>
double LiquidSources<D>::fillNozzle(InterfaceState<D>& in, const Grid<D>& grid,
                                    const Nozzle<D>& nozzle, int region) const {
  Index<D> lo, hi;
  nozzle.cellBox(grid, in.band + grid.dx(), lo, hi);
  RegionalLevelSet<D>& liquid = in.phi[static_cast<std::size_t>(region)];
  growBox(liquid, grid, lo, hi);
  const double dx = grid.dx(), cell = std::pow(dx, D);
  double filled = 0.0;  // by the Heaviside ramp, as enclosedVolume
  forEachIndexInBox<D>(lo, hi - Index<D>::Ones(), [&](const Index<D>& c) {
    const float d = static_cast<float>(nozzle.distance(grid.cellCenter(c)));
    const float before = liquid.value(c);
    liquid.set(c, std::min(before, d));
    filled += (heavisideRamp(liquid.value(c), dx) - heavisideRamp(before, dx)) * cell;
    for (std::size_t r = 0; r < in.phi.size(); ++r)
      if (static_cast<int>(r) != region && in.phi[r].inBox(c))
        in.phi[r].set(c, std::max(in.phi[r].value(c), -d));
  });
  return filled;
}

// Seeds on the nozzle's wall (the cylinder with no end; with `with_cap` also its end inside the
// domain, where the first liquid's front starts): the liquid's particles facing out, and those of
// the region outside facing in, each moved onto the exact surface. Where the region outside is
// the liquid itself (a nozzle under its own surface) no wall is seeded.
template <int D>
void LiquidSources<D>::seedNozzleWall(SimState<D>& state, const Nozzle<D>& nozzle, int region,
                                      bool with_cap, std::uint64_t draw) const {
  InterfaceState<D>& in = state.interfaces;
  const Grid<D>& grid = state.grid;
  const double dx = grid.dx();
  for (ParticleSet<D>& set : state.particles) clearNozzleParticles(set, nozzle, dx);
  const auto surface = [&](const Vec<D>& x) {
    return with_cap ? nozzle.distance(x) : nozzle.radial(x) - nozzle.wall_radius;
  };
  Index<D> lo, hi;
  nozzle.cellBox(grid, 2 * dx, lo, hi);
  RegionalLevelSet<D> inside(grid, lo, hi, in.band), outside(grid, lo, hi, in.band);
  inside.forEachCell([&](const Index<D>& c) {
    const float d = static_cast<float>(surface(grid.cellCenter(c)));
    inside.set(c, d);
    outside.set(c, -d);
  });
  const auto inNozzle = [&](const Vec<D>& x) {
    return nozzle.height(x) < nozzle.depth || (with_cap && nozzle.radial(x) < nozzle.wall_radius);
  };
  for (const bool liquid_side : {true, false}) {
    ParticleSet<D> seeds =
        seedParticles(liquid_side ? inside : outside, grid, *particles_, region, draw);
    snapToExactSurface<D>(
        [&](std::size_t, const Vec<D>& x) { return liquid_side ? surface(x) : -surface(x); }, dx,
        seeds);
    for (std::size_t p = 0; p < seeds.size(); ++p) {
      const Vec<D>& x = seeds.position[p];
      if (!inNozzle(x)) continue;
      // The region across the wall from the liquid, a cell out along the liquid's normal.
      const Vec<D> n = liquid_side ? seeds.normal[p] : Vec<D>(-seeds.normal[p]);
      const int across = in.chi(grid.cellContaining(x + dx * n));
      if (across == region) continue;
      const int owner = liquid_side ? region : across;
      state.particles[static_cast<std::size_t>(owner)].add(x, seeds.normal[p]);
    }
  }
}

template <int D>
void LiquidSources<D>::run(SimState<D>& state, double dt) {
  bool poured = false;
  double total = 0.0;
  for (std::size_t i = 0; i < sources_.size(); ++i) {
    const SourceSpec& s = sources_[i];
    const Nozzle<D> nozzle = nozzleOf<D>(s, state.grid);
    double volume = 0.0;
    // The interfaces move this substep with u_G as the last projection left it: the patch's
    // flux comes in during this substep where that projection poured (the first substep of a
    // source moves nothing beyond the nozzle; the one after its stop still carries the flux).
    const int region = fedRegion(state.interfaces, state.grid, nozzle, s.region);
    if (pouring_[i] != 0) volume += nozzle.rate(state.grid) * dt;
    pouring_[i] = pours(s, state.time) ? 1 : 0;
    if (pouring_[i] != 0) {
      const double filled = fillNozzle(state.interfaces, state.grid, nozzle, region);
      // Counted once, when the source starts: what later fills add back (φ's transport left
      // the wall's cells short) is not inflow, and volume control holds the region to the rest.
      if (started_[i] == 0) volume += filled;
      poured = true;
    }
    state.interfaces.table[region].rest_volume += volume;
    fed_[i] = region;
    added_[i] += volume;
    total += added_[i];
  }
  if (poured) projectOverlapsAndRebuild(state.interfaces);
  if (poured && particles_ && state.particles.size() == state.interfaces.phi.size()) {
    for (std::size_t i = 0; i < sources_.size(); ++i) {
      if (pouring_[i] == 0) continue;
      // Seeding draws apart from grid_to_particle's and the emitters'.
      const std::uint64_t draw = (static_cast<std::uint64_t>(state.substep) + 1) |
                                 (static_cast<std::uint64_t>(i) << 40) | (1ull << 62);
      seedNozzleWall(state, nozzleOf<D>(sources_[i], state.grid), fed_[i], started_[i] == 0, draw);
    }
  }
  for (std::size_t i = 0; i < sources_.size(); ++i)
    if (pouring_[i] != 0) started_[i] = 1;
  diagnostics_.clear();
  for (std::size_t i = 0; i < sources_.size(); ++i)
    diagnostics_["volume_added." + sources_[i].name] = added_[i];
  diagnostics_["volume_added"] = total;
}

template <int D>
void LiquidSources<D>::saveState(std::vector<char>& out) const {
  state_bytes::putVector(out, added_);
  state_bytes::putVector(out, started_);
  state_bytes::putVector(out, pouring_);
}

template <int D>
void LiquidSources<D>::loadState(const SimState<D>&, const char*& p, const char* end) {
  std::vector<double> added;
  std::vector<std::int64_t> started, pouring;
  state_bytes::getVector(p, end, added);
  state_bytes::getVector(p, end, started);
  state_bytes::getVector(p, end, pouring);
  if (added.size() != sources_.size() || started.size() != sources_.size() ||
      pouring.size() != sources_.size())
    throw StateFormatError("liquid_sources: saved for another number of /sources");
  added_ = std::move(added);
  started_ = std::move(started);
  pouring_ = std::move(pouring);
}

template class LiquidSources<2>;
template class LiquidSources<3>;

}  // namespace bubblesim::cpu
