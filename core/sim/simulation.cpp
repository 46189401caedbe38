#include "core/sim/simulation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>

#include "core/sim/region_loss.h"
#include "core/sim/state_bytes.h"
#include "core/sim/time_step_limits.h"

namespace bubblesim {

template <int D>
Simulation<D>::Simulation(const Scene& scene, SimState<D> state)
    : scene_(scene), state_(std::move(state)) {}

template <int D>
std::vector<std::string> Simulation<D>::stageNames() const {
  std::vector<std::string> names;
  for (const auto& s : stages_) names.push_back(s->name());
  return names;
}

template <int D>
const Stage<D>* Simulation<D>::stage(const std::string& name) const {
  for (const auto& s : stages_)
    if (s->name() == name) return s.get();
  return nullptr;
}

template <int D>
TimeStepLimit Simulation<D>::tightestLimit() const {
  TimeStepLimit best =
      advectiveLimit(scene_.time.cfl, state_.grid.dx(), speedBound(state_.velocity));
  for (const auto& s : stages_) {
    const TimeStepLimit l = s->limit(state_);
    if (l.dt < best.dt) best = l;
  }
  return best;
}

namespace {

// Whether every value is finite: one parallel pass without early exit (a blow-up is rare, the
// scan runs after every stage).
bool allFinite(const float* values, std::size_t count) {
  bool finite = true;
#pragma omp parallel for schedule(static) reduction(&& : finite)
  for (std::ptrdiff_t n = 0; n < static_cast<std::ptrdiff_t>(count); ++n)
    finite = std::isfinite(values[n]) && finite;
  return finite;
}

}  // namespace

template <int D>
void Simulation<D>::checkFinite(const std::string& stage) const {
  auto fail = [&](const char* field) {
    std::ostringstream msg;
    msg << "numerical blow-up in frame " << state_.frame + 1 << ", stage \"" << stage
        << "\": " << field << " holds NaN or Inf (t = " << state_.time
        << " s); nothing of this frame was written";
    throw NumericalError(msg.str());
  };
  for (int a = 0; a < D; ++a)
    if (!allFinite(state_.velocity.component(a).data(), state_.velocity.component(a).size()))
      fail("velocity");
  const Field<float, D>& phi = state_.interfaces.phi_global;
  if (!allFinite(&phi[0], phi.size())) fail("phi_G");
}

template <int D>
std::vector<RegionSize> Simulation<D>::regionSizes() const {
  const InterfaceState<D>& in = state_.interfaces;
  std::vector<RegionSize> sizes(in.phi.size());
  for (std::size_t id = 1; id < in.phi.size(); ++id) {
    const RegionalLevelSet<D>& phi = in.phi[id];
    sizes[id].volume = enclosedVolume(phi, state_.grid);
    sizes[id].deep = std::any_of(phi.data(), phi.data() + phi.storedCells(),
                                 [&](float v) { return v <= -phi.band(); });
  }
  return sizes;
}

template <int D>
void Simulation<D>::checkRegionsKept(const Stage<D>& stage) {
  if (!stage.changesRegionLevelSets()) return;
  std::vector<RegionSize> sizes = regionSizes();
  const RegionLoss lost =
      stage.recordsRegionChanges()
          ? RegionLoss{}
          : firstLostRegion(region_sizes_, sizes, std::pow(state_.grid.dx(), D), D);
  region_sizes_ = std::move(sizes);
  const InterfaceState<D>& in = state_.interfaces;
  if (lost.region < 0) return;
  std::ostringstream msg;
  msg << "numerical failure in frame " << state_.frame + 1 << ", stage \"" << stage.name()
      << "\": region \"" << in.table[lost.region].name << "\" lost "
      << static_cast<int>(std::lround(100.0 * (1.0 - lost.after / lost.before)))
      << "% of its volume in this stage (" << lost.before << " -> " << lost.after
      << ") with no topology event (t = " << state_.time
      << " s); nothing of this frame was written";
  throw NumericalError(msg.str());
}

template <int D>
void Simulation<D>::requireSubstepAllowed(const FrameStats& stats, const TimeStepLimit& limit,
                                          double remaining) const {
  // The cap is reached, not predicted: a limit that is tight for a few substeps (a droplet's
  // impact squeezing the air out below it) would, extrapolated, fail a frame that finishes
  // well within the cap (configs/examples/droplet_3d.json: one substep's CFL dt implied 281
  // substeps, the frame took 41).
  if (stats.substeps < scene_.time.max_substeps) return;
  std::ostringstream msg;
  msg << "frame " << stats.frame << ": the " << limit.name << " limit (dt = " << limit.dt
      << " s) needs more than /time/max_substeps = " << scene_.time.max_substeps
      << " substeps per frame (" << remaining
      << " s of the frame left); raise /time/max_substeps or /time/fps (shorter frames)";
  throw NumericalError(msg.str());
}

template <int D>
void Simulation<D>::runStage(Stage<D>& stage, double dt, FrameStats& stats) {
  if (region_sizes_.empty()) region_sizes_ = regionSizes();  // the run's first stage
  const auto t0 = std::chrono::steady_clock::now();
  stage.run(state_, dt);
  stats.stage_seconds[stage.name()] +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  checkFinite(stage.name());
  checkRegionsKept(stage);
  for (const auto& [figure, value] : stage.diagnostics()) {
    const std::string key = stage.name() + "." + figure;
    auto it = stats.diagnostics.find(key);
    if (it == stats.diagnostics.end() || value > it->second) stats.diagnostics[key] = value;
  }
}

template <int D>
FrameStats Simulation<D>::advanceFrame(const std::atomic<bool>* stop) {
  FrameStats stats;
  stats.frame = state_.frame + 1;
  for (const auto& s : stages_) stats.stage_seconds[s->name()] = 0.0;
  const double frame_dt = 1.0 / scene_.time.fps;
  const double end = stats.frame * frame_dt;
  double smallest = std::numeric_limits<double>::infinity();  // the smallest limited substep

  while (state_.time < end - 1e-12 * frame_dt) {
    if (stop && stop->load()) {
      stats.interrupted = true;
      return stats;
    }
    // Limits: the tightest one sets the substep unless the frame ends first.
    const TimeStepLimit limit = tightestLimit();
    const double remaining = end - state_.time;
    requireSubstepAllowed(stats, limit, remaining);
    const double dt = std::min(limit.dt, remaining);
    if (limit.dt < remaining && limit.dt < smallest) {
      smallest = limit.dt;
      stats.dt_limit = limit.name;
    }
    // The stages in pipeline order, each timed and checked.
    for (const auto& s : stages_) runStage(*s, dt, stats);
    state_.time = (remaining - dt <= 1e-12 * frame_dt) ? end : state_.time + dt;
    ++stats.substeps;
    ++state_.substep;
  }
  state_.frame = stats.frame;
  stats.time = state_.time;
  stats.events = std::move(state_.topology_events);
  state_.topology_events.clear();
  return stats;
}

namespace {

using state_bytes::get;
using state_bytes::getVector;
using state_bytes::put;
using state_bytes::putVector;

template <int D>
void putIndex(std::vector<char>& out, const Index<D>& c) {
  for (int a = 0; a < D; ++a) put<std::int32_t>(out, c[a]);
}

template <int D>
Index<D> getIndex(const char*& p, const char* end) {
  Index<D> c;
  for (int a = 0; a < D; ++a) c[a] = get<std::int32_t>(p, end);
  return c;
}

template <int D>
void putPoints(std::vector<char>& out, const std::vector<Vec<D>>& points) {
  put<std::uint64_t>(out, points.size());
  for (const Vec<D>& x : points)
    for (int a = 0; a < D; ++a) put<double>(out, x[a]);
}

template <int D>
void getPoints(const char*& p, const char* end, std::vector<Vec<D>>& points) {
  const auto n = get<std::uint64_t>(p, end);
  if (n > static_cast<std::uint64_t>(end - p) / (D * sizeof(double)))
    throw StateFormatError("truncated particles");
  points.resize(static_cast<std::size_t>(n));
  for (Vec<D>& x : points)
    for (int a = 0; a < D; ++a) x[a] = get<double>(p, end);
}

template <typename T, int D>
void getField(const char*& p, const char* end, Field<T, D>& field, const char* what) {
  std::vector<T> values;
  getVector(p, end, values);
  if (values.size() != field.size())
    throw StateFormatError(std::string(what) + ": " + std::to_string(values.size()) +
                           " values for a grid of " + std::to_string(field.size()) + " cells");
  std::copy(values.begin(), values.end(), field.data());
}

template <int D>
void putMac(std::vector<char>& out, const MacField<D>& u) {
  for (int a = 0; a < D; ++a) putVector(out, u.component(a));
}

template <int D>
void getMac(const char*& p, const char* end, MacField<D>& u, const char* what) {
  for (int a = 0; a < D; ++a) {
    std::vector<float> values;
    getVector(p, end, values);
    if (values.size() != u.component(a).size())
      throw StateFormatError(std::string(what) + ": face count does not match the grid");
    u.component(a) = std::move(values);
  }
}

// The rows saveState wrote: the scene's regions (the names must match) and those the topology
// stage split off or the emitters released since (docs/method.md §4 step 4, "Sources"), re-added
// in their order so that ids and names agree. An emitted row (no parent) is followed by its
// phase index.
void loadRegionTable(const char*& p, const char* end, const std::vector<Phase>& phases,
                     RegionTable& table) {
  const int rows = get<std::int32_t>(p, end);
  if (rows < table.size() || rows > (1 << 24))
    throw StateFormatError("saved for another number of regions");
  for (int r = 0; r < rows; ++r) {
    const std::string name = state_bytes::getString(p, end);
    const int parent = get<std::int32_t>(p, end);
    const int merged_into = get<std::int32_t>(p, end);
    if (r >= table.size()) {
      if (parent >= r) throw StateFormatError("a split region without its parent");
      if (parent >= 0) {
        table.addChild(parent);
      } else {
        const int phase = get<std::int32_t>(p, end);
        if (phase < 0 || phase >= static_cast<int>(phases.size()))
          throw StateFormatError("an emitted region of a phase the scene does not have");
        table.addEmitted(name, phase, phases[static_cast<std::size_t>(phase)]);
      }
      table[r].name = name;
    } else if (table[r].name != name) {
      throw StateFormatError("saved for other regions (\"" + name + "\" where the scene has \"" +
                             table[r].name + "\")");
    }
    if (merged_into >= rows) throw StateFormatError("a region merged into one that is not saved");
    table[r].merged_into = merged_into;
    table[r].rest_volume = get<double>(p, end);
  }
}

}  // namespace

template <int D>
std::vector<char> Simulation<D>::saveState() const {
  using namespace state_bytes;
  std::vector<char> out;
  const SimState<D>& s = state_;
  put<std::int32_t>(out, D);
  putIndex<D>(out, s.grid.resolution());
  put<double>(out, s.time);
  put<std::int32_t>(out, s.frame);
  put<std::int64_t>(out, s.substep);
  putMac(out, s.velocity);
  putMac(out, s.interface_curvature);
  const InterfaceState<D>& in = s.interfaces;
  put<float>(out, in.band);
  putVector(out, std::vector<std::int32_t>(in.chi.data(), in.chi.data() + in.chi.size()));
  putVector(out,
            std::vector<float>(in.phi_global.data(), in.phi_global.data() + in.phi_global.size()));
  put<std::int32_t>(out, in.table.size());
  for (const RegionInfo& r : in.table.rows()) {
    putString(out, r.name);
    put<std::int32_t>(out, r.parent);
    put<std::int32_t>(out, r.merged_into);
    if (r.id >= scene_.regionCount() && r.parent < 0) put<std::int32_t>(out, r.phase);  // emitted
    put<double>(out, r.rest_volume);
  }
  put<std::uint64_t>(out, in.phi.size());
  for (const RegionalLevelSet<D>& phi : in.phi) {
    putIndex<D>(out, phi.lo());
    putIndex<D>(out, phi.hi());
    put<float>(out, phi.band());
    putVector(out, std::vector<float>(phi.data(), phi.data() + phi.storedCells()));
  }
  put<std::uint64_t>(out, s.particles.size());
  for (const ParticleSet<D>& set : s.particles) {
    putPoints<D>(out, set.position);
    putPoints<D>(out, set.normal);
  }
  if (scene_.interfacial_flow) {  // scenes without films keep their checkpoints' layout
    putPoints<D>(out, s.film.position);
    putPoints<D>(out, s.film.normal);
    putPoints<D>(out, s.film.velocity);
    putVector(out, s.film.volume);
    putVector(out, s.film.surfactant);
    putVector(out, s.film.id);
    putVector(out, s.film.area);  // the derived ones too: the next substep's limit reads them
    putVector(out, s.film.thickness);
    putVector(out, s.film.concentration);
    put<std::int64_t>(out, s.film.next_id);
  }
  put<std::uint64_t>(out, stages_.size());
  for (const auto& stage : stages_) {
    putString(out, stage->name());
    std::vector<char> blob;
    stage->saveState(blob);
    putVector(out, blob);
  }
  return out;
}

template <int D>
void Simulation<D>::loadState(const std::vector<char>& bytes) {
  using namespace state_bytes;
  region_sizes_.clear();  // the next stage starts from the restored regions
  const char* p = bytes.data();
  const char* end = p + bytes.size();
  SimState<D>& s = state_;
  if (get<std::int32_t>(p, end) != D) throw StateFormatError("saved for another dimension");
  if (getIndex<D>(p, end) != s.grid.resolution())
    throw StateFormatError("saved for another grid resolution");
  s.time = get<double>(p, end);
  s.frame = get<std::int32_t>(p, end);
  s.substep = get<std::int64_t>(p, end);
  getMac(p, end, s.velocity, "velocity");
  getMac(p, end, s.interface_curvature, "interface curvature");
  InterfaceState<D>& in = s.interfaces;
  in.band = get<float>(p, end);
  getField(p, end, in.chi, "chi_G");
  getField(p, end, in.phi_global, "phi_G");
  in.table = RegionTable(scene_);  // the saved rows past the scene's are re-added in order
  loadRegionTable(p, end, scene_.phases, in.table);
  if (get<std::uint64_t>(p, end) != static_cast<std::uint64_t>(in.table.size()))
    throw StateFormatError("saved for another number of regional level sets");
  in.phi.resize(static_cast<std::size_t>(in.table.size()));
  for (RegionalLevelSet<D>& phi : in.phi) {
    const Index<D> lo = getIndex<D>(p, end);
    const Index<D> hi = getIndex<D>(p, end);
    const float band = get<float>(p, end);
    std::vector<float> values;
    getVector(p, end, values);
    RegionalLevelSet<D> restored(s.grid, lo, hi, band);
    if (restored.lo() != lo || restored.hi() != hi || restored.storedCells() != values.size())
      throw StateFormatError("a regional level set does not fit the grid");
    std::copy(values.begin(), values.end(), restored.data());
    phi = std::move(restored);
  }
  s.particles.resize(static_cast<std::size_t>(get<std::uint64_t>(p, end)));
  for (ParticleSet<D>& set : s.particles) {
    getPoints<D>(p, end, set.position);
    getPoints<D>(p, end, set.normal);
    if (set.normal.size() != set.position.size())
      throw StateFormatError("particle normals do not match the positions");
  }
  if (scene_.interfacial_flow) {
    FilmParticles<D>& film = s.film;
    film = FilmParticles<D>();
    getPoints<D>(p, end, film.position);
    getPoints<D>(p, end, film.normal);
    getPoints<D>(p, end, film.velocity);
    getVector(p, end, film.volume);
    getVector(p, end, film.surfactant);
    getVector(p, end, film.id);
    getVector(p, end, film.area);
    getVector(p, end, film.thickness);
    getVector(p, end, film.concentration);
    film.next_id = get<std::int64_t>(p, end);
    const std::size_t n = film.position.size();
    if (film.normal.size() != n || film.velocity.size() != n || film.volume.size() != n ||
        film.surfactant.size() != n || film.id.size() != n || film.area.size() != n ||
        film.thickness.size() != n || film.concentration.size() != n)
      throw StateFormatError("film particle attributes do not match the positions");
  }
  if (get<std::uint64_t>(p, end) != stages_.size())
    throw StateFormatError("saved for another set of stages");
  for (const auto& stage : stages_) {
    const std::string name = getString(p, end);
    if (name != stage->name())
      throw StateFormatError("saved stage \"" + name + "\" where this run has \"" + stage->name() +
                             "\"");
    std::vector<char> blob;
    getVector(p, end, blob);
    const char* q = blob.data();
    stage->loadState(s, q, blob.data() + blob.size());
    if (q != blob.data() + blob.size())
      throw StateFormatError("stage \"" + name + "\": state of the wrong size");
  }
  if (p != end) throw StateFormatError("trailing bytes after the state");
}

template class Simulation<2>;
template class Simulation<3>;

}  // namespace bubblesim
