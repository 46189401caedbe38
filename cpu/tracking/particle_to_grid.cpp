// \brief Particle-to-grid propagation (MLSLS appendix B, Algorithm 1): for each cell within r_CP
// of E_i, the closest particle p, the MLS fit at p, the Newton projection x_proj of the cell
// centre, and φ_i = ±|x_c − x_proj| (or ±|x_c − x_p| when that is closer). Closest particles are
// exact within two cells of a particle and carried outward layer by layer from the neighbours'
// candidates beyond (the closest-point propagation of level-set reinitialisation); cells of the
// box outside the band keep the side they were on.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "core/flow/mac_interpolation.h"
#include "core/flow/views_of.h"
#include "cpu/tracking/levelset_tracker.h"
#include "cpu/tracking/mls_surface.h"
#include "cpu/tracking/mlsls_tracker.h"
#include "cpu/tracking/region_parallel.h"

namespace bubblesim::cpu {
namespace {

// Calls f(neighbour local index) for the up to 3^D - 1 neighbours of local cell c in box m.
template <int D, typename F>
void forEachNeighbour(const Index<D>& c, const Index<D>& m, const std::size_t stride[3], F&& f) {
  Index<D> k = Index<D>::Constant(-1);
  while (true) {
    bool inside = !k.isZero();
    std::size_t n = 0;
    for (int a = 0; a < D && inside; ++a) {
      const int v = c[a] + k[a];
      inside = v >= 0 && v < m[a];
      n += static_cast<std::size_t>(v) * stride[a];
    }
    if (inside) f(n);
    int a = 0;
    for (; a < D; ++a) {
      if (++k[a] <= 1) break;
      k[a] = -1;
    }
    if (a == D) break;
  }
}

// The zero level's own error (reconstruction, redistancing) in cells, on top of the travel:
// a cell within it of the previous interface may change sides at rest.
constexpr double kSideTolerance = 0.5;

// |u(x)| Δt: how far the flow carried the interface near x this substep.
template <int D>
double travelAt(const InterfaceTravel& travel, const Vec<D>& x) {
  double at[3] = {0.0, 0.0, 0.0}, g[3], u[3];
  for (int a = 0; a < D; ++a) at[a] = x[a];
  gridCoordinate(travel.velocity.shape, at, g);
  sampleVelocityAt(travel.velocity, g, u);
  return std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]) * travel.dt;
}

// The box of a region's rebuilt level set: the whole grid, or the cells within `reach` of a
// particle plus every cell that was inside. A region's interior may reach farther from its
// particles than the band (a bath bounded by the domain's walls, whose particles sample only its
// top); those cells keep their side through the out-of-band vote (signOutsideBand).
template <int D>
void regionBox(const ParticleSet<D>& particles, const Grid<D>& grid, int reach, bool whole_grid,
               const RegionalLevelSet<D>& previous, Index<D>& lo, Index<D>& hi) {
  lo = Index<D>::Zero();
  hi = whole_grid ? grid.resolution() : Index<D>::Zero();
  if (whole_grid || particles.empty()) return;
  lo = Index<D>::Constant(std::numeric_limits<int>::max());
  hi = Index<D>::Constant(std::numeric_limits<int>::min());
  for (const Vec<D>& x : particles.position) {
    const Index<D> c = grid.cellContaining(x);
    lo = lo.cwiseMin(c);
    hi = hi.cwiseMax(c);
  }
  lo -= Index<D>::Constant(reach);
  hi += Index<D>::Constant(reach + 1);
  previous.forEachCell([&](const Index<D>& c) {
    if (previous.value(c) >= 0) return;
    lo = lo.cwiseMin(c);
    hi = hi.cwiseMax(c + Index<D>::Ones());
  });
}

// The rebuilt level set's box as the reconstruction walks it: extents, strides, local indices.
template <int D>
struct BoxWalk {
  explicit BoxWalk(const RegionalLevelSet<D>& phi) : phi(phi), m(phi.hi() - phi.lo()) {
    for (int a = 1; a < D; ++a) stride[a] = stride[a - 1] * static_cast<std::size_t>(m[a - 1]);
  }
  std::size_t localOf(const Index<D>& c) const {
    std::size_t n = 0;
    for (int a = 0; a < D; ++a) n += static_cast<std::size_t>(c[a] - phi.lo()[a]) * stride[a];
    return n;
  }
  template <typename F>
  void forEachNeighbourOf(std::size_t n, F&& f) const {
    forEachNeighbour<D>(phi.cellAt(n) - phi.lo(), m, stride, f);
  }

  const RegionalLevelSet<D>& phi;
  const Index<D> m;
  std::size_t stride[3] = {1, 1, 1};
};

enum : char { kUnknown = 0, kQueued = 1, kBand = 2 };

// The closest particle of every box cell within `reach` layers of a particle's cell (-1 where
// none was found; status kBand marks the reached cells). Exact within two cells of a particle;
// each outer layer takes the best of its known neighbours' candidates (closest-point
// propagation), and two Jacobi passes repair candidates the layer order got wrong.
template <int D>
std::vector<std::int32_t> closestParticles(const ParticleSet<D>& particles, const Grid<D>& grid,
                                           const NeighbourGrid<D>& neighbours,
                                           const BoxWalk<D>& box, int reach,
                                           std::vector<char>& status) {
  const std::size_t count = box.phi.storedCells();
  const double dx = grid.dx();
  std::vector<std::int32_t> closest(count, -1);
  auto centreOf = [&](std::size_t n) { return grid.cellCenter(box.phi.cellAt(n)); };
  auto distance2 = [&](std::int32_t p, const Vec<D>& x) {
    return (particles.position[static_cast<std::size_t>(p)] - x).squaredNorm();
  };

  // Layer 0: the cells holding a particle and their neighbours, with their exact closest.
  std::vector<std::size_t> frontier;
  for (const Vec<D>& x : particles.position) {
    const std::size_t n = box.localOf(grid.cellContaining(x));
    if (status[n] == kUnknown) {
      status[n] = kQueued;
      frontier.push_back(n);
    }
  }
  const std::size_t holding = frontier.size();
  for (std::size_t f = 0; f < holding; ++f)
    box.forEachNeighbourOf(frontier[f], [&](std::size_t n) {
      if (status[n] != kUnknown) return;
      status[n] = kQueued;
      frontier.push_back(n);
    });
#pragma omp parallel for schedule(dynamic, 256)
  for (std::ptrdiff_t f = 0; f < static_cast<std::ptrdiff_t>(frontier.size()); ++f) {
    const std::size_t n = frontier[static_cast<std::size_t>(f)];
    closest[n] = static_cast<std::int32_t>(neighbours.closest(centreOf(n), 2.0 * dx));
  }
  for (std::size_t n : frontier) status[n] = kBand;

  // Outer layers: each new cell takes the best of its known neighbours' closest particles.
  for (int layer = 1; layer <= reach && !frontier.empty(); ++layer) {
    std::vector<std::size_t> next;
    for (std::size_t f : frontier)
      box.forEachNeighbourOf(f, [&](std::size_t n) {
        if (status[n] != kUnknown) return;
        status[n] = kQueued;
        next.push_back(n);
      });
#pragma omp parallel for schedule(dynamic, 256)
    for (std::ptrdiff_t f = 0; f < static_cast<std::ptrdiff_t>(next.size()); ++f) {
      const std::size_t n = next[static_cast<std::size_t>(f)];
      const Vec<D> x = centreOf(n);
      double best = std::numeric_limits<double>::infinity();
      box.forEachNeighbourOf(n, [&](std::size_t k) {
        if (status[k] != kBand || closest[k] < 0) return;
        const double d2 = distance2(closest[k], x);
        if (d2 < best || (d2 == best && closest[k] < closest[n])) {
          best = d2;
          closest[n] = closest[k];
        }
      });
    }
    for (std::size_t n : next) status[n] = kBand;
    frontier = std::move(next);
  }

  // Two Jacobi passes over the reached cells repair candidates the layer order got wrong.
  std::vector<std::size_t> reached;
  for (std::size_t n = 0; n < count; ++n)
    if (status[n] == kBand) reached.push_back(n);
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<std::int32_t> improved(closest);
#pragma omp parallel for schedule(dynamic, 256)
    for (std::ptrdiff_t r = 0; r < static_cast<std::ptrdiff_t>(reached.size()); ++r) {
      const std::size_t n = reached[static_cast<std::size_t>(r)];
      const Vec<D> x = centreOf(n);
      double best =
          closest[n] < 0 ? std::numeric_limits<double>::infinity() : distance2(closest[n], x);
      box.forEachNeighbourOf(n, [&](std::size_t k) {
        if (closest[k] < 0) return;
        const double d2 = distance2(closest[k], x);
        if (d2 < best) {
          best = d2;
          improved[n] = closest[k];
        }
      });
    }
    closest.swap(improved);
  }
  return closest;
}

// The band: the reached cells within r_CP of their closest particle (status stays kBand, every
// other cell becomes kUnknown), and one MLS fit per distinct closest particle, slot[p] its index.
template <int D>
struct BandFits {
  std::vector<std::size_t> cells;
  std::vector<std::int32_t> slot;
  std::vector<MlsFit<D>> fits;
};

template <int D>
BandFits<D> fitBand(const ParticleSet<D>& particles, const Grid<D>& grid,
                    const NeighbourGrid<D>& neighbours, const RegionalLevelSet<D>& phi,
                    const std::vector<std::int32_t>& closest, double r_cp, double r_mls,
                    std::vector<char>& status, std::vector<OwnFit<D>>* own) {
  const std::size_t count = phi.storedCells();
  BandFits<D> band;
  band.slot.assign(particles.size(), -1);
  std::vector<std::size_t> fitted;
  for (std::size_t n = 0; n < count; ++n) {
    if (status[n] != kBand) continue;
    const std::size_t p = static_cast<std::size_t>(closest[n]);
    if (closest[n] < 0 || (particles.position[p] - grid.cellCenter(phi.cellAt(n))).norm() > r_cp) {
      status[n] = kUnknown;
      continue;
    }
    band.cells.push_back(n);
    if (band.slot[p] < 0) {
      band.slot[p] = static_cast<std::int32_t>(fitted.size());
      fitted.push_back(p);
    }
  }
  for (std::size_t n = 0; n < count; ++n)
    if (status[n] != kBand) status[n] = kUnknown;
  band.fits.resize(fitted.size());
  if (own) own->assign(particles.size(), OwnFit<D>{});
#pragma omp parallel for schedule(dynamic, 64)
  for (std::ptrdiff_t k = 0; k < static_cast<std::ptrdiff_t>(fitted.size()); ++k) {
    const std::size_t p = fitted[static_cast<std::size_t>(k)];
    MlsFit<D>& fit = band.fits[static_cast<std::size_t>(k)];
    fit = fitMls(particles, neighbours, p, r_mls, grid.dx());
    if (!own) continue;
    // What grid_to_particle needs of this fit. The hull clamps a projection as the points do,
    // up to rounding where a 3D hull drops a point within rounding of an edge
    // (TestMlsSurface.GridToParticleTakingParticleToGridsFitsMatchesFittingAgain).
    const MlsProjection<D> at = projectOntoMls(fit, particles.position[p]);
    (*own)[p] = {at.normal, at.distance,
                 projectOntoMls(fit, particles.position[p], MlsModel::kCircleConsistent).curvature,
                 true};
  }
  return band;
}

// φ_i on the band cells: the signed distance to the closest particle's MLS fit (or to the
// particle where that is closer), with the side rules of reconstructLevelSet's comment.
template <int D>
void signedDistanceOnBand(const ParticleSet<D>& particles, const Grid<D>& grid,
                          const BandFits<D>& band, const std::vector<std::int32_t>& closest,
                          const RegionalLevelSet<D>& previous, const InterfaceTravel* travel,
                          RegionalLevelSet<D>& phi) {
  const double dx = grid.dx();
#pragma omp parallel for schedule(dynamic, 256)
  for (std::ptrdiff_t b = 0; b < static_cast<std::ptrdiff_t>(band.cells.size()); ++b) {
    const std::size_t n = band.cells[static_cast<std::size_t>(b)];
    const std::size_t p = static_cast<std::size_t>(closest[n]);
    const MlsFit<D>& fit = band.fits[static_cast<std::size_t>(band.slot[p])];
    const Vec<D> x = grid.cellCenter(phi.cellAt(n));
    const MlsProjection<D> proj = projectOntoMls(fit, x);
    const Vec<D> to_particle = x - particles.position[p];
    const double dp = to_particle.norm();
    double value = proj.distance;
    if (!(std::abs(value) < dp)) value = (particles.normal[p].dot(to_particle) < 0 ? -dp : dp);
    // Beyond the end of a surface (a filament's tip, the projection clamped to the neighbours'
    // extent) the offset to the fit is tangential and its side says nothing: take the side of
    // the closest particle's own normal (appendix B's fallback). A vote of the neighbours'
    // normals on their own offsets, used before, sums both sides of a filament thinner than
    // r_MLS; far from it the farther side outweighs the nearer and flips the sign, and the
    // overlap fix then turns the two agreeing bands into a spurious zero level that reseeding
    // fills with particles (vortex in a box, docs/validation.md).
    if (proj.clamped || fit.degree < 2)
      value = particles.normal[p].dot(to_particle) < 0 ? -std::abs(value) : std::abs(value);
    const double before = previous.value(phi.cellAt(n));
    if (travel && (value < 0) != (before < 0) &&
        std::abs(before) > kSideTolerance * dx + travelAt(*travel, x))
      value = -value;
    phi.setStored(n, static_cast<float>(value));
  }
}

// Outside the band: ±band, one side per connected piece of the cells outside the band, the
// side most of its cells had before this substep. The interface moved at most r_N/2 (the CFL
// bound) and stays inside the new band, so no piece changed sides; a flood fill of signs from
// the band would leak through any gap in it. Taking each cell's own previous side instead
// freezes every band cell that had a wrong sign when the band moved off it (the wake of a
// filament tip); within a piece such cells are few and the majority repairs them.
template <int D>
void signOutsideBand(const BoxWalk<D>& box, const std::vector<char>& status, float band,
                     const RegionalLevelSet<D>& previous, RegionalLevelSet<D>& phi) {
  const std::size_t count = phi.storedCells();
  std::vector<char> visited(count, 0);
  std::vector<std::size_t> stack, piece;
  for (std::size_t seed = 0; seed < count; ++seed) {
    if (status[seed] == kBand || visited[seed]) continue;
    piece.clear();
    std::ptrdiff_t vote = 0;
    visited[seed] = 1;
    stack.push_back(seed);
    while (!stack.empty()) {
      const std::size_t n = stack.back();
      stack.pop_back();
      piece.push_back(n);
      vote += previous.value(phi.cellAt(n)) < 0 ? -1 : 1;
      const Index<D> c = phi.cellAt(n) - phi.lo();
      for (int a = 0; a < D; ++a)
        for (int side : {-1, 1}) {
          const int v = c[a] + side;
          if (v < 0 || v >= box.m[a]) continue;
          const std::size_t k = side > 0 ? n + box.stride[a] : n - box.stride[a];
          if (status[k] == kBand || visited[k]) continue;
          visited[k] = 1;
          stack.push_back(k);
        }
    }
    for (std::size_t n : piece) {
      const bool inside = vote == 0 ? previous.value(phi.cellAt(n)) < 0 : vote < 0;
      phi.setStored(n, inside ? -band : band);
    }
  }
}

}  // namespace

template <int D>
std::size_t reconstructLevelSet(const ParticleSet<D>& particles, const Grid<D>& grid, float band,
                                const MlslsSettings& settings, bool whole_grid,
                                const RegionalLevelSet<D>& previous, RegionalLevelSet<D>& phi,
                                const InterfaceTravel* travel, std::vector<OwnFit<D>>* own) {
  if (own) own->clear();
  const double dx = grid.dx();
  const double r_cp = band;
  const int reach = static_cast<int>(std::ceil(r_cp / dx)) + 1;
  Index<D> lo, hi;
  regionBox(particles, grid, reach, whole_grid, previous, lo, hi);
  phi = RegionalLevelSet<D>(grid, lo, hi, band);
  const std::size_t count = phi.storedCells();
  if (count == 0) return 0;
  if (particles.empty()) {
    for (std::size_t n = 0; n < count; ++n)
      phi.setStored(n, previous.value(phi.cellAt(n)) < 0 ? -band : band);
    return 0;
  }
  const BoxWalk<D> box(phi);
  const NeighbourGrid<D> neighbours(grid, particles.position);
  std::vector<char> status(count, kUnknown);
  const std::vector<std::int32_t> closest =
      closestParticles(particles, grid, neighbours, box, reach, status);
  const BandFits<D> fits = fitBand(particles, grid, neighbours, phi, closest, r_cp,
                                   settings.mls_radius * dx, status, own);
  signedDistanceOnBand(particles, grid, fits, closest, previous, travel, phi);
  signOutsideBand(box, status, band, previous, phi);
  std::size_t fallbacks = 0;
  for (const MlsFit<D>& fit : fits.fits) fallbacks += fit.degree < 2 ? 1 : 0;
  return fallbacks;
}

template <int D>
void ParticleToGrid<D>::run(SimState<D>& state, double dt) {
  const InterfaceTravel travel{constView(state.velocity), dt};
  InterfaceState<D>& in = state.interfaces;
  std::size_t particles = 0, band_cells = 0, fallbacks = 0;
  state.particle_own_fit.resize(in.phi.size());
  std::vector<std::size_t> region_fallbacks(in.phi.size(), 0);
  forEachRegion(
      in.phi.size(), [&](std::size_t id) { return state.particles[id].size(); },
      [&](std::size_t id) {
        RegionalLevelSet<D> rebuilt;
        region_fallbacks[id] =
            reconstructLevelSet(state.particles[id], state.grid, in.band, this->settings_, id == 0,
                                in.phi[id], rebuilt, &travel, &state.particle_own_fit[id]);
        in.phi[id] = std::move(rebuilt);
      });
  for (std::size_t id = 0; id < in.phi.size(); ++id) {
    fallbacks += region_fallbacks[id];
    particles += state.particles[id].size();
  }
  state.particle_own_fit_substep = state.substep;
  projectOverlapsAndRebuild(in);
  for (const RegionalLevelSet<D>& phi : in.phi)
    for (std::size_t n = 0; n < phi.storedCells(); ++n)
      band_cells += std::abs(phi.data()[n]) < in.band ? 1 : 0;
  this->diagnostics_ = {{"particles", static_cast<double>(particles)},
                        {"band_cells", static_cast<double>(band_cells)},
                        {"fit_fallbacks", static_cast<double>(fallbacks)}};
}

template std::size_t reconstructLevelSet<2>(const ParticleSet<2>&, const Grid<2>&, float,
                                            const MlslsSettings&, bool, const RegionalLevelSet<2>&,
                                            RegionalLevelSet<2>&, const InterfaceTravel*,
                                            std::vector<OwnFit<2>>*);
template std::size_t reconstructLevelSet<3>(const ParticleSet<3>&, const Grid<3>&, float,
                                            const MlslsSettings&, bool, const RegionalLevelSet<3>&,
                                            RegionalLevelSet<3>&, const InterfaceTravel*,
                                            std::vector<OwnFit<3>>*);
template class ParticleToGrid<2>;
template class ParticleToGrid<3>;

}  // namespace bubblesim::cpu
