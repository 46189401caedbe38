#include "core/scene/scene_parser.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <stdexcept>

#include "core/grid/math_constants.h"
#include "core/scene/json_object.h"
#include "core/scene/number_text.h"
#include "core/scene/parameters.h"
#include "core/scene/quality_preset.h"
#include "core/scene/scene_error.h"
#include "core/scene/velocity_expression.h"

namespace bubblesim {
namespace {

using json = nlohmann::json;

const char* const kAxisNames[3] = {"x", "y", "z"};
constexpr double kMaxCellsPerAxis = param::kResolutionPerAxis.maximum.value;

Point toPoint(const std::vector<double>& v) {
  Point p{0.0, 0.0, 0.0};
  for (std::size_t a = 0; a < v.size() && a < 3; ++a) p[a] = v[a];
  return p;
}

std::vector<double> zeros(int d) {
  return std::vector<double>(static_cast<std::size_t>(d), 0.0);
}

// Names become OpenVDB grid names and file names: keep them portable, and short enough that
// "<name>_particles.0001.vdb.tmp.<pid>" stays within a file system's 255-byte file names.
constexpr std::size_t kLongestName = 100;

void requirePortableName(const std::string& value, const std::string& pointer) {
  if (value.empty()) throw SceneError(pointer, "must not be empty");
  if (value.size() > kLongestName)
    throw SceneError(pointer, "is " + std::to_string(value.size()) + " bytes long, at most " +
                                  std::to_string(kLongestName) +
                                  " (it becomes part of file names)");
  // A scene's name is a folder (out/<name>) and a prefix of file names: "." and ".." name folders.
  if (value.find_first_not_of('.') == std::string::npos)
    throw SceneError(pointer,
                     "\"" + value + "\" names a folder, not a file name; use a letter or digit");
  for (char c : value) {
    if (!isPortableChar(c))
      throw SceneError(pointer, "\"" + value + "\" may use only letters, digits, '_', '-' and '.'");
  }
}

// Region names become grid names beside the fixed ones of a frame file.
void requireRegionGridName(const std::string& value, const std::string& pointer) {
  for (const char* reserved : {"surface", "vel", "points"})
    if (value == reserved)
      throw SceneError(pointer, "\"" + value +
                                    "\" is reserved for a grid of every frame file; choose another "
                                    "region name");
}

// The object's "name": portable, no grid name of the frame files, and not in `names` (then
// added); `clash` says why a name already there is refused.
std::string newGridName(JsonObject& o, std::set<std::string>& names, const std::string& clash) {
  const std::string name = o.string("name");
  requirePortableName(name, o.pointerOf("name"));
  requireRegionGridName(name, o.pointerOf("name"));
  if (!names.insert(name).second)
    throw SceneError(o.pointerOf("name"), "\"" + name + "\" " + clash);
  return name;
}

// "$comment": one string, or an array of strings for a comment of several lines.
void requireCommentText(const nlohmann::json& document) {
  const auto comment = document.find("$comment");
  if (comment == document.end() || comment->is_string()) return;
  if (comment->is_array()) {
    for (std::size_t i = 0; i < comment->size(); ++i)
      if (!(*comment)[i].is_string())
        throw SceneError("/$comment/" + std::to_string(i), "must be a string");
    return;
  }
  throw SceneError("/$comment", "must be a string or an array of strings");
}

// The index of `value`, a choice already checked, among p's options: BoundaryKind and
// TrackerKind list their values in that order.
int optionIndex(const Parameter& p, const std::string& value) {
  for (int i = 0; i < p.option_count; ++i)
    if (value == p.options[i]) return i;
  throw std::logic_error(std::string(p.pointer) + ": \"" + value + "\" is not an option");
}

std::uint64_t fnv1a(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

class Parser {
 public:
  explicit Parser(int dimension) : d_(dimension) {}

  Shape shape(json& node, const std::string& pointer) const {
    JsonObject o(node, pointer);
    const std::string type = o.choice("type", {"sphere", "circle", "ellipsoid", "ellipse", "box",
                                               "halfspace", "union", "difference", "intersection"});
    if (d_ == 3 && (type == "circle" || type == "ellipse"))
      throw SceneError(o.pointerOf("type"), "\"" + type + "\" is a 2D shape; use \"" +
                                                (type == "circle" ? "sphere" : "ellipsoid") +
                                                "\" in 3D");
    Shape s;
    if (type == "sphere" || type == "circle") {
      s.kind = Shape::Kind::kSphere;
      s.center = toPoint(o.numbers("center", d_));
      s.radius = o.number(param::kRadius);
      if (o.has("mode")) shapeMode(o.object("mode"), s);
    } else if (type == "ellipsoid" || type == "ellipse") {
      s.kind = Shape::Kind::kEllipsoid;
      s.center = toPoint(o.numbers("center", d_));
      const std::vector<double> semi = o.numbers("semi_axes", d_);
      for (int a = 0; a < d_; ++a)
        checkRange(param::kSemiAxes, semi[static_cast<std::size_t>(a)],
                   o.pointerOf("semi_axes") + "/" + std::to_string(a));
      s.semi_axes = toPoint(semi);
      if (o.has("rotation")) s.axes = rotatedAxes(o.object("rotation"));
    } else if (type == "box") {
      s.kind = Shape::Kind::kBox;
      s.min = toPoint(o.numbers("min", d_));
      s.max = toPoint(o.numbers("max", d_));
      for (int a = 0; a < d_; ++a)
        if (!(s.min[a] < s.max[a]))
          throw SceneError(o.pointerOf("max") + "/" + std::to_string(a),
                           "must be greater than min along " + std::string(kAxisNames[a]));
    } else if (type == "halfspace") {
      s.kind = Shape::Kind::kHalfSpace;
      s.point = toPoint(o.numbers("point", d_));
      s.normal = unitVector(o, "normal");
    } else {
      s.kind = type == "union"        ? Shape::Kind::kUnion
               : type == "difference" ? Shape::Kind::kDifference
                                      : Shape::Kind::kIntersection;
      json& list = o.array("shapes");
      const std::size_t minimum = type == "union" ? 1 : 2;  // a difference, an intersection: 2
      if (list.size() < minimum)
        throw SceneError(o.pointerOf("shapes"), std::string(type == "intersection" ? "an " : "a ") +
                                                    type + " needs at least " +
                                                    std::to_string(minimum) + " shapes");
      for (std::size_t i = 0; i < list.size(); ++i)
        s.children.push_back(shape(list[i], o.pointerOf("shapes") + "/" + std::to_string(i)));
    }
    o.rejectUnknownKeys();
    return s;
  }

  // A direction given with any non-zero length, normalised.
  Point unitVector(JsonObject& o, const std::string& key) const {
    Point v = toPoint(o.numbers(key, d_));
    double length = 0.0;
    for (int a = 0; a < d_; ++a) length += v[a] * v[a];
    length = std::sqrt(length);
    if (!(length > 0)) throw SceneError(o.pointerOf(key), "must not be the zero vector");
    for (int a = 0; a < d_; ++a) v[a] /= length;
    return v;
  }

  // {"n", "amplitude", "axis"}: r = R(1 + ε cos nθ) in 2D, R(1 + ε P_n(cos θ)) in 3D.
  void shapeMode(JsonObject o, Shape& s) const {
    s.mode_n = o.integer(param::kModeNumber);
    s.mode_amplitude = o.number(param::kModeAmplitude);
    if (o.has("axis")) s.mode_axis = unitVector(o, "axis");
    o.rejectUnknownKeys();
  }

  // {"degrees", "axis"}: the ellipsoid's axes turned by `degrees` (counter-clockwise) about
  // `axis` (3D; default z, the only axis in 2D), by Rodrigues' formula.
  std::array<Point, 3> rotatedAxes(JsonObject o) const {
    const double angle = o.number("degrees") * kPi / 180.0;
    Point k{0.0, 0.0, 1.0};
    if (d_ == 3 && o.has("axis")) k = unitVector(o, "axis");
    o.rejectUnknownKeys();  // "axis" in 2D is unknown: the plane has one rotation axis
    const double c = std::cos(angle), sn = std::sin(angle);
    std::array<Point, 3> axes{};
    for (std::size_t i = 0; i < 3; ++i) {
      Point e{0.0, 0.0, 0.0};
      e[i] = 1.0;
      const Point k_cross_e{k[1] * e[2] - k[2] * e[1], k[2] * e[0] - k[0] * e[2],
                            k[0] * e[1] - k[1] * e[0]};
      for (std::size_t a = 0; a < 3; ++a)
        axes[i][a] = c * e[a] + sn * k_cross_e[a] + (1.0 - c) * k[i] * k[a];
    }
    return axes;
  }

  int d_;
};

void parseDomain(JsonObject o, int d, DomainSpec& domain) {
  domain.origin = toPoint(o.numbers("origin", d, zeros(d)));
  const std::vector<double> size = o.numbers("size", d);
  for (int a = 0; a < d; ++a)
    checkRange(param::kDomainSize, size[a], o.pointerOf("size") + "/" + std::to_string(a));
  domain.size = toPoint(size);

  json& res = o.raw("resolution");
  std::vector<int> cells(static_cast<std::size_t>(d), 0);
  if (res.is_number()) {
    // One integer: cells along x; the other axes follow from the cubic cell size.
    const int nx = o.integer(param::kResolution);
    const double dx = size[0] / nx;
    for (int a = 0; a < d; ++a) {
      const double n = size[a] / dx;
      if (n > kMaxCellsPerAxis)  // before the cast below: out-of-range double -> int is UB
        throw SceneError(o.pointerOf("resolution"),
                         std::string("gives more than 1e9 cells along ") + kAxisNames[a]);
      if (std::abs(n - std::round(n)) > 1e-6 * n)
        throw SceneError(o.pointerOf("resolution"),
                         "size along " + std::string(kAxisNames[a]) + " (" + numberText(size[a]) +
                             ") is not a whole number of cells of dx = " + numberText(dx) +
                             "; give the resolution per axis or change size");
      cells[static_cast<std::size_t>(a)] = static_cast<int>(std::round(n));
    }
    res = cells;
  } else {
    const std::vector<double> given = o.numbers("resolution", d);
    for (int a = 0; a < d; ++a) {
      const std::string p = o.pointerOf("resolution") + "/" + std::to_string(a);
      if (given[a] != std::floor(given[a])) throw SceneError(p, "must be an integer");
      if (std::abs(given[a]) > kMaxCellsPerAxis)  // found by tools/fuzz.sh (UBSan)
        throw SceneError(p, "is out of range: at most 1e9 cells per axis");
      checkRange(param::kResolutionPerAxis, given[a], p);
      cells[static_cast<std::size_t>(a)] = static_cast<int>(given[a]);
    }
  }
  for (int a = 0; a < d; ++a) domain.resolution[a] = cells[static_cast<std::size_t>(a)];
  domain.dx = size[0] / cells[0];
  for (int a = 1; a < d; ++a) {
    const double dxa = size[a] / cells[static_cast<std::size_t>(a)];
    if (std::abs(dxa - domain.dx) > 1e-9 * domain.dx) {
      const long cells_a = std::max(1L, std::lround(size[a] / domain.dx));
      throw SceneError(o.pointerOf("resolution") + "/" + std::to_string(a),
                       "cells must be cubic: size/resolution is " + numberText(domain.dx) +
                           " along x but " + numberText(dxa) + " along " + kAxisNames[a] +
                           "; use " + std::to_string(cells_a) + " cells along " + kAxisNames[a] +
                           " with size " + numberText(cells_a * domain.dx) +
                           ", or change the sizes");
    }
  }
  for (int a = d; a < 3; ++a) domain.resolution[a] = 1;
  o.rejectUnknownKeys();
}

void parseTime(JsonObject o, TimeSpec& time) {
  time.fps = o.number(param::kFps);
  time.frames = o.integer(param::kFrames);
  time.cfl = o.number(param::kCfl);
  time.max_substeps = o.integer(param::kMaxSubsteps);
  o.rejectUnknownKeys();
}

std::vector<Phase> parsePhases(JsonObject& o, json& node) {
  std::vector<Phase> phases;
  if (node.empty()) throw SceneError(o.pointer(), "define at least one phase");
  for (auto it = node.begin(); it != node.end(); ++it) {
    const std::string key = it.key();
    requirePortableName(key, o.pointerOf(key));
    JsonObject p = o.object(key);
    Phase phase;
    phase.name = key;
    phase.kind =
        p.choice("kind", {"liquid", "gas"}) == "liquid" ? PhaseKind::kLiquid : PhaseKind::kGas;
    phase.density = p.number(param::kDensity);
    phase.viscosity = p.number(param::kViscosity);
    p.rejectUnknownKeys();
    phases.push_back(phase);
  }
  return phases;
}

int phaseIndex(JsonObject& o, const std::vector<Phase>& phases) {
  const std::string name = o.string("phase");
  std::vector<std::string> names;
  for (std::size_t i = 0; i < phases.size(); ++i) {
    if (phases[i].name == name) return static_cast<int>(i);
    names.push_back(phases[i].name);
  }
  std::string msg = "no phase named \"" + name + "\" in /phases";
  const std::string suggestion = didYouMean(name, names);
  if (!suggestion.empty()) msg += " (did you mean \"" + suggestion + "\"?)";
  throw SceneError(o.pointerOf("phase"), msg);
}

void parseBoundary(JsonObject o, int d, Scene& scene) {
  for (int a = 0; a < d; ++a)
    for (int side = 0; side < 2; ++side) {
      const std::string key = std::string(kAxisNames[a]) + (side == 0 ? "-" : "+");
      const std::string v = o.choice(key, optionsOf(param::kBoundary), param::kBoundary.text);
      scene.boundary[a][side] = static_cast<BoundaryKind>(optionIndex(param::kBoundary, v));
    }
  o.rejectUnknownKeys();
}

void parseOutput(JsonObject o, OutputSpec& out) {
  out.folder = o.string(param::kOutputFolder);
  out.prefix = o.string(param::kOutputPrefix);
  requirePortableName(out.prefix, o.pointerOf("prefix"));
  out.z_up = optionIndex(param::kUpAxis, o.string(param::kUpAxis)) == 1;
  JsonObject g = o.optionalObject("grids");
  out.surface = g.boolean(param::kGridSurface);
  out.regions = g.boolean(param::kGridRegions);
  out.velocity = g.boolean(param::kGridVelocity);
  out.particles = g.boolean(param::kGridParticles);
  out.region_ids = g.boolean(param::kGridRegionIds);
  g.rejectUnknownKeys();
  o.rejectUnknownKeys();
}

void parseMethod(JsonObject o, int dimension, MethodSpec& m) {
  m.tracker = static_cast<TrackerKind>(optionIndex(param::kTracker, o.string(param::kTracker)));
  m.advection = optionIndex(param::kAdvection, o.string(param::kAdvection)) == 0
                    ? AdvectionScheme::kMacCormack
                    : AdvectionScheme::kSemiLagrangian;
  JsonObject levelset = o.optionalObject("levelset");
  m.levelset_curvature = static_cast<LevelSetCurvatureScheme>(
      optionIndex(param::kLevelSetCurvature, levelset.string(param::kLevelSetCurvature)));
  m.levelset_volume_correction = levelset.boolean(param::kLevelSetVolumeCorrection);
  levelset.rejectUnknownKeys();
  m.band_cells = o.number(param::kNarrowBand);
  m.volume_control = o.boolean(param::kVolumeControl);
  JsonObject mls = o.optionalObject("mlsls");
  m.particles_per_cell = mls.integer(param::kParticlesPerCell, defaultParticlesPerCell(dimension));
  m.mls_radius = mls.number(param::kMlsRadius);
  m.removal_radius =
      mls.number(param::kRemovalRadius, defaultRemovalRadius(m.particles_per_cell, dimension));
  m.min_neighbours = mls.integer(param::kMinNeighbours);
  m.max_surface_offset = mls.number(param::kMaxSurfaceOffset, defaultMaxSurfaceOffset(dimension));
  m.volume_correction = mls.boolean(param::kVolumeCorrection);
  mls.rejectUnknownKeys();
  JsonObject topology = o.optionalObject("topology");
  m.topology.split = topology.boolean(param::kTopologySplit);
  m.topology.min_fragment_cells = topology.integer(param::kMinFragmentCells);
  m.topology.merge_liquids = topology.boolean(param::kMergeLiquids);
  m.topology.burst_after = topology.number(param::kBurstAfter);
  topology.rejectUnknownKeys();
  JsonObject p = o.optionalObject("pressure");
  m.pressure_tolerance = p.number(param::kPressureTolerance);
  m.pressure_max_iterations = p.integer(param::kPressureMaxIterations);
  p.rejectUnknownKeys();
  o.rejectUnknownKeys();
}

// {"frame": F, "merge": "smallest", "every": N}: the smallest bubble merges with a neighbour at
// frame F and, with "every", at F + N, F + 2N, ... up to the last frame; one EventSpec each.
void parseSmallestMerge(JsonObject& e, const Scene& scene, EventSpec event,
                        std::vector<EventSpec>& events) {
  e.choice("merge", {"smallest"});
  const int every = e.has("every") ? e.integer(param::kEventEvery) : 0;
  e.rejectUnknownKeys();
  int bubbles = 0;
  for (int id = 1; id < scene.regionCount(); ++id)
    if (scene.phaseOf(id).kind == PhaseKind::kGas) ++bubbles;
  if (bubbles < 2)
    throw SceneError(e.pointerOf("merge"),
                     "needs at least two gas regions besides the ambient to merge (the scene "
                     "has " +
                         std::to_string(bubbles) + ")");
  event.smallest = true;
  for (int frame = event.frame; frame <= scene.time.frames; frame += every) {
    event.frame = frame;
    events.push_back(event);
    if (every == 0) break;
  }
}

// /events: each {"frame": F, "merge": [A, B]} names two regions of the scene and a frame of the
// run, or {"frame": F, "merge": "smallest"[, "every": N]}; sorted by frame (stable), as the
// topology stage fires them.
std::vector<EventSpec> parseEvents(json& list, const Scene& scene) {
  std::vector<EventSpec> events;
  for (std::size_t i = 0; i < list.size(); ++i) {
    JsonObject e(list[i], "/events/" + std::to_string(i));
    EventSpec event;
    event.pointer = e.pointer();
    event.frame = e.integer(param::kEventFrame);
    if (event.frame > scene.time.frames)
      throw SceneError(e.pointerOf("frame"), "is past the run's last frame (/time/frames = " +
                                                 std::to_string(scene.time.frames) + ")");
    if (e.has("merge") && e.raw("merge").is_string()) {
      parseSmallestMerge(e, scene, event, events);
      continue;
    }
    if (e.has("every"))
      throw SceneError(e.pointerOf("every"), "repeats only a \"merge\": \"smallest\" event");
    json& names = e.array("merge");
    if (names.size() != 2 || !names[0].is_string() || !names[1].is_string())
      throw SceneError(e.pointerOf("merge"),
                       "must be two region names, e.g. [\"bubble_a\", \"bubble_b\"], or "
                       "\"smallest\"");
    int ids[2] = {-1, -1};
    for (std::size_t k = 0; k < 2; ++k) {
      event.merge[k] = names[k].get<std::string>();
      for (int id = 0; id < scene.regionCount(); ++id)
        if (scene.region(id).name == event.merge[k]) ids[k] = id;
      if (ids[k] < 0)
        throw SceneError(e.pointerOf("merge") + "/" + std::to_string(k),
                         "names no region of the scene (\"" + event.merge[k] + "\")");
    }
    if (ids[0] == ids[1]) throw SceneError(e.pointerOf("merge"), "names the same region twice");
    if (scene.phaseOf(ids[0]).kind != scene.phaseOf(ids[1]).kind)
      throw SceneError(e.pointerOf("merge"),
                       "names a gas region and a liquid one: only regions "
                       "of one kind merge (a bubble bursts into gas)");
    e.rejectUnknownKeys();
    events.push_back(std::move(event));
  }
  std::stable_sort(events.begin(), events.end(),
                   [](const EventSpec& a, const EventSpec& b) { return a.frame < b.frame; });
  return events;
}

// "start" and "stop" of an emitter or a source: stop defaults to the run's `end`; without a
// stop the start must come before it (else `idle` says what would happen), and stop > start.
void parseActiveTime(JsonObject& o, const Parameter& start_key, const Parameter& stop_key,
                     double end, const char* idle, double& start, double& stop) {
  start = o.number(start_key);
  if (!o.has("stop") && start >= end)
    throw SceneError(o.pointerOf("start"),
                     "is at or after the end of the run (" + numberText(end) + " s): " + idle);
  stop = o.number(stop_key, end);
  if (stop <= start)
    throw SceneError(o.pointerOf("stop"), "must be after /start (" + numberText(start) + " s)");
}

// /emitters/i/radius: one radius, or [smallest, largest] for radii drawn uniformly between.
void parseEmitterRadius(JsonObject& e, const Scene& scene, EmitterSpec& emitter) {
  const std::string at = e.pointerOf(keyOf(param::kEmitterRadius));
  if (e.has("radius") && e.raw("radius").is_array()) {
    const std::vector<double> range = e.numbers("radius", 2);
    for (std::size_t k = 0; k < 2; ++k)
      checkRange(param::kEmitterRadiusRange, range[k], at + "/" + std::to_string(k));
    if (range[0] > range[1])
      throw SceneError(at, "must be [smallest, largest]: " + numberText(range[0]) + " > " +
                               numberText(range[1]));
    emitter.radius_min = range[0];
    emitter.radius_max = range[1];
  } else {
    emitter.radius_min = emitter.radius_max = e.number(param::kEmitterRadius);
  }
  const double dx = scene.domain.dx;
  if (emitter.radius_min < dx)
    throw SceneError(at, "a bubble of radius " + numberText(emitter.radius_min) +
                             " is under one cell (dx = " + numberText(dx) +
                             "): the grid cannot resolve it; raise the radius or the resolution");
  double shortest = scene.domain.size[0];
  for (int a = 1; a < scene.dimension; ++a) shortest = std::min(shortest, scene.domain.size[a]);
  if (2 * emitter.radius_max >= shortest)
    throw SceneError(at, "a bubble of radius " + numberText(emitter.radius_max) +
                             " does not fit in the domain (shortest edge " + numberText(shortest) +
                             ")");
}

// /emitters/i/box: where the bubbles' centres are drawn, inside the domain (min = max on an
// axis: a plane, line or point of release).
void parseEmitterBox(JsonObject box, const Scene& scene, EmitterSpec& emitter) {
  const int d = scene.dimension;
  const std::vector<double> lo = box.numbers("min", d), hi = box.numbers("max", d);
  box.rejectUnknownKeys();
  for (int a = 0; a < d; ++a) {
    const std::size_t k = static_cast<std::size_t>(a);
    const double first = scene.domain.origin[k], last = first + scene.domain.size[k];
    if (lo[k] > hi[k])
      throw SceneError(
          box.pointerOf("min") + "/" + std::to_string(a),
          "is above /max on this axis (" + numberText(lo[k]) + " > " + numberText(hi[k]) + ")");
    if (lo[k] < first || hi[k] > last)
      throw SceneError(box.pointerOf(lo[k] < first ? "min" : "max") + "/" + std::to_string(a),
                       "lies outside the domain [" + numberText(first) + ", " + numberText(last) +
                           "] on this axis");
  }
  emitter.min = toPoint(lo);
  emitter.max = toPoint(hi);
}

// Some centre of the box must keep the smallest bubble kEmitterClearanceCells from the walls;
// otherwise no bubble could ever form and the emitter would wait for the whole run.
void requireRoomInTheBox(const Scene& scene, const EmitterSpec& emitter, const std::string& at) {
  const double reach = emitter.radius_min + kEmitterClearanceCells * scene.domain.dx;
  for (int a = 0; a < scene.dimension; ++a) {
    const std::size_t k = static_cast<std::size_t>(a);
    const double first = scene.domain.origin[k] + reach;
    const double last = scene.domain.origin[k] + scene.domain.size[k] - reach;
    if (std::max(first, emitter.min[k]) > std::min(last, emitter.max[k]))
      throw SceneError(at, "has no centre on axis " + std::to_string(a) +
                               " where a bubble of radius " + numberText(emitter.radius_min) +
                               " keeps " + numberText(kEmitterClearanceCells) +
                               " cells from the walls (centres within [" + numberText(first) +
                               ", " + numberText(last) + "])");
  }
}

// /emitters: each {"name", "phase" (a gas), "box": {"min", "max"}, "rate", "radius"[, "start",
// "stop"]}. `names` holds the regions' names; an emitter's name is new to it.
std::vector<EmitterSpec> parseEmitters(json& list, const Scene& scene,
                                       std::set<std::string>& names) {
  std::vector<EmitterSpec> emitters;
  bool liquid = false;
  for (int id = 0; id < scene.regionCount(); ++id)
    liquid = liquid || scene.phaseOf(id).kind == PhaseKind::kLiquid;
  const double end = scene.time.frames / scene.time.fps;
  for (std::size_t i = 0; i < list.size(); ++i) {
    JsonObject e(list[i], "/emitters/" + std::to_string(i));
    EmitterSpec emitter;
    emitter.pointer = e.pointer();
    emitter.name = newGridName(e, names,
                               "is already the name of a region or an emitter (its bubbles are "
                               "named after it)");
    emitter.phase = phaseIndex(e, scene.phases);
    if (scene.phases[static_cast<std::size_t>(emitter.phase)].kind != PhaseKind::kGas)
      throw SceneError(e.pointerOf("phase"), "must be a gas phase: an emitter releases bubbles");
    if (!liquid)
      throw SceneError(e.pointer(),
                       "needs a liquid region (or a liquid ambient) for its "
                       "bubbles to form in; the scene has none");
    parseEmitterBox(e.object("box"), scene, emitter);
    emitter.rate = e.number(param::kEmitterRate);
    parseEmitterRadius(e, scene, emitter);
    requireRoomInTheBox(scene, emitter, e.pointerOf("box"));
    parseActiveTime(e, param::kEmitterStart, param::kEmitterStop, end, "no bubble would come",
                    emitter.start, emitter.stop);
    e.rejectUnknownKeys();
    emitters.push_back(std::move(emitter));
  }
  return emitters;
}

// /sources/i/side and /centre: a side of the box (x- ... z+; z only in 3D) and the centre of
// the inflow disk on it, its coordinates along the side's other axes in axis order.
void parseSourcePlace(JsonObject& o, const Scene& scene, SourceSpec& source) {
  const int d = scene.dimension;
  const std::vector<std::string> sides{"x-", "x+", "y-", "y+", "z-", "z+"};
  const std::string side = o.choice("side", sides);
  const int k = static_cast<int>(std::find(sides.begin(), sides.end(), side) - sides.begin());
  if (k / 2 >= d)
    throw SceneError(o.pointerOf("side"), "names a z side, which a 2D scene does not have");
  source.axis = k / 2;
  source.side = k % 2;
  const std::vector<double> in_plane = o.numbers("centre", d - 1);
  const std::size_t n = static_cast<std::size_t>(source.axis);
  source.centre[n] = scene.domain.origin[n] + source.side * scene.domain.size[n];
  for (int a = 0, m = 0; a < d; ++a) {
    if (a == source.axis) continue;
    const std::size_t ka = static_cast<std::size_t>(a);
    source.centre[ka] = in_plane[static_cast<std::size_t>(m++)];
  }
  source.radius = o.number(param::kSourceRadius);
  const double dx = scene.domain.dx;
  if (source.radius < dx)
    throw SceneError(o.pointerOf("radius"), "is under one cell (dx = " + numberText(dx) +
                                                "): no face of the side would carry the inflow");
  // The disk keeps one cell from the side's edges: the nozzle's wall stays inside the domain.
  for (int a = 0, m = 0; a < d; ++a) {
    if (a == source.axis) continue;
    const std::size_t ka = static_cast<std::size_t>(a);
    const double first = scene.domain.origin[ka] + dx;
    const double last = scene.domain.origin[ka] + scene.domain.size[ka] - dx;
    if (source.centre[ka] - source.radius < first || source.centre[ka] + source.radius > last)
      throw SceneError(o.pointerOf("centre") + "/" + std::to_string(m),
                       "puts the inflow disk (radius " + numberText(source.radius) +
                           ") within one cell of the side's edge along " + kAxisNames[a] +
                           " (the disk must lie within [" + numberText(first) + ", " +
                           numberText(last) + "])");
    ++m;
  }
}

// /sources: each {"name", "region" (a liquid region), "side", "centre", "radius", "speed"[,
// "start", "stop"]}. The liquid they add must displace fluid through an open side.
std::vector<SourceSpec> parseSources(json& list, const Scene& scene) {
  std::vector<SourceSpec> sources;
  std::set<std::string> names;
  bool open = false;
  for (int a = 0; a < scene.dimension; ++a)
    open = open || scene.boundary[a][0] == BoundaryKind::kOpen ||
           scene.boundary[a][1] == BoundaryKind::kOpen;
  const double end = scene.time.frames / scene.time.fps;
  for (std::size_t i = 0; i < list.size(); ++i) {
    JsonObject o(list[i], "/sources/" + std::to_string(i));
    SourceSpec source;
    source.pointer = o.pointer();
    source.name = o.string("name");
    requirePortableName(source.name, o.pointerOf("name"));
    if (!names.insert(source.name).second)
      throw SceneError(o.pointerOf("name"), "\"" + source.name + "\" names another source too");
    const std::string region = o.string("region");
    source.region = -1;
    for (int id = 1; id < scene.regionCount(); ++id)
      if (scene.region(id).name == region) source.region = id;
    if (source.region < 0)
      throw SceneError(o.pointerOf("region"), "names no region of /regions (\"" + region + "\")");
    if (scene.phaseOf(source.region).kind != PhaseKind::kLiquid)
      throw SceneError(o.pointerOf("region"),
                       "names a gas region (\"" + region + "\"): a source adds liquid");
    if (!open)
      throw SceneError(o.pointer(),
                       "adds liquid to a closed box: set a side of /boundary to \"open\" for "
                       "the fluid it displaces to leave through");
    if (scene.velocity.prescribed)
      throw SceneError(o.pointer(),
                       "needs a solved flow; /velocity/prescribed sets the velocity instead");
    parseSourcePlace(o, scene, source);
    source.speed = o.number(param::kSourceSpeed);
    parseActiveTime(o, param::kSourceStart, param::kSourceStop, end, "no liquid would come",
                    source.start, source.stop);
    o.rejectUnknownKeys();
    sources.push_back(std::move(source));
  }
  return sources;
}

// /interfacial_flow: the film seeded on every interface (thickness, surfactant, spacing).
InterfacialFlowSpec parseInterfacialFlow(JsonObject o, const Scene& scene) {
  if (scene.regionCount() < 2)
    throw SceneError(o.pointer(), "needs an interface: /regions has none besides the ambient");
  InterfacialFlowSpec film;
  film.thickness = o.number(param::kFilmThickness);
  film.surfactant = o.number(param::kFilmSurfactant);
  film.spacing = o.number(param::kFilmSpacing);
  film.temperature = o.number(param::kFilmTemperature);
  film.density = o.number(param::kFilmDensity);
  o.rejectUnknownKeys();
  return film;
}

// One field of the "velocity" block: an expression per axis, "0" when not given, checked at the
// domain centre.
VelocityFieldSpec parseVelocityField(JsonObject o, const Scene& scene) {
  const int d = scene.dimension;
  VelocityFieldSpec field;
  for (int a = 0; a < 3; ++a) {
    const std::string key = kAxisNames[a];
    field.pointers[a] = o.pointerOf(key);
    if (a >= d) {
      if (o.has(key))
        throw SceneError(o.pointerOf(key), "a 2D scene has no z velocity; remove the key");
      continue;
    }
    field.expressions[a] = o.string(key, param::kVelocityExpression.text);
  }
  o.rejectUnknownKeys();
  Point centre{};
  for (int a = 0; a < d; ++a) centre[a] = scene.domain.origin[a] + 0.5 * scene.domain.size[a];
  checkVelocityField(field, d, centre);
  return field;
}

void parseVelocity(JsonObject o, Scene& scene) {
  if (o.has("prescribed") && o.has("initial"))
    throw SceneError(o.pointerOf("initial"),
                     "give either \"prescribed\" (a kinematic scene: the flow is not solved) or "
                     "\"initial\" (the velocity at t = 0 of a simulated flow), not both");
  if (o.has("prescribed"))
    scene.velocity.prescribed = parseVelocityField(o.object("prescribed"), scene);
  if (o.has("initial")) scene.velocity.initial = parseVelocityField(o.object("initial"), scene);
  o.allow("prescribed");
  o.allow("initial");
  o.rejectUnknownKeys();
}

}  // namespace

Scene parseScene(json document, const std::string& name) {
  JsonObject root(document, "");
  Scene scene;
  scene.dimension = root.integer("dimension");
  if (scene.dimension != 2 && scene.dimension != 3)
    throw SceneError("/dimension", "must be 2 or 3 (got " + std::to_string(scene.dimension) + ")");
  const int d = scene.dimension;
  // Before any method or time key is read: the preset fills the keys the scene leaves out.
  scene.quality = root.string(param::kQuality);
  applyQualityPreset(scene.quality, document);
  scene.name = root.string("name", name);
  requirePortableName(scene.name, "/name");
  scene.seed = static_cast<std::uint64_t>(root.integer(param::kSeed));

  parseDomain(root.object("domain"), d, scene.domain);
  parseTime(root.optionalObject("time"), scene.time);
  const std::vector<double> g0 =
      d == 2 ? std::vector<double>{0.0, -9.81} : std::vector<double>{0.0, -9.81, 0.0};
  const std::vector<double> gravity = root.numbers("gravity", d, g0);
  for (int a = 0; a < d; ++a)
    checkRange(param::kGravity, gravity[static_cast<std::size_t>(a)],
               root.pointerOf("gravity") + "/" + std::to_string(a));
  scene.gravity = toPoint(gravity);
  scene.surface_tension = root.number(param::kSurfaceTension);

  JsonObject phases = root.object("phases");
  scene.phases = parsePhases(phases, root.raw("phases"));
  phases.rejectUnknownKeys();

  JsonObject ambient = root.object("ambient");
  scene.ambient.name = ambient.string(param::kAmbientName);
  requirePortableName(scene.ambient.name, ambient.pointerOf("name"));
  requireRegionGridName(scene.ambient.name, ambient.pointerOf("name"));
  scene.ambient.phase = phaseIndex(ambient, scene.phases);
  ambient.rejectUnknownKeys();

  std::set<std::string> names{scene.ambient.name};
  json& regions = root.array(keyOf(param::kRegions), /*required=*/!param::kRegions.has_default);
  const Parser parser(d);
  for (std::size_t i = 0; i < regions.size(); ++i) {
    JsonObject r(regions[i], "/regions/" + std::to_string(i));
    RegionSpec region;
    region.name = newGridName(r, names,
                              "is used twice (names must be unique, the ambient region's "
                              "included)");
    region.phase = phaseIndex(r, scene.phases);
    region.shape = parser.shape(r.raw("shape"), r.pointerOf("shape"));
    r.rejectUnknownKeys();
    scene.regions.push_back(std::move(region));
  }

  // Optional and without defaults: a scene without it resolves (and hashes) as before.
  if (root.has("velocity")) parseVelocity(root.object("velocity"), scene);
  root.allow("velocity");
  parseBoundary(root.optionalObject("boundary"), d, scene);
  parseOutput(root.optionalObject("output"), scene.output);
  parseMethod(root.optionalObject("method"), scene.dimension, scene.method);
  if (scene.output.particles && scene.method.tracker != TrackerKind::kMlsls)
    throw SceneError("/output/grids/particles",
                     "the levelset tracker has no particles: set /method/tracker to \"mlsls\" "
                     "or this key to false");

  if (root.has("interfacial_flow"))
    scene.interfacial_flow = parseInterfacialFlow(root.object("interfacial_flow"), scene);
  // Left out of the resolved scene when absent: scenes without emitters or sources hash as before.
  if (root.has(keyOf(param::kEmitters)))
    scene.emitters = parseEmitters(root.array(keyOf(param::kEmitters)), scene, names);
  if (root.has(keyOf(param::kSources)))
    scene.sources = parseSources(root.array(keyOf(param::kSources)), scene);
  scene.events = parseEvents(root.array(keyOf(param::kEvents), /*required=*/false), scene);
  root.allow("$schema");   // for editors; not part of the resolved scene
  root.allow("$comment");  // what the scene shows, for its readers; not part of it either
  root.rejectUnknownKeys();
  requireCommentText(document);
  for (const char* key : {"$schema", "$comment"})
    if (document.contains(key)) document.erase(key);

  scene.resolved = std::move(document);
  scene.hash = sceneHashOf(scene.resolved);
  return scene;
}

std::string sceneHashOf(const nlohmann::json& resolved) {
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx",
                static_cast<unsigned long long>(fnv1a(resolved.dump())));
  return hex;
}

}  // namespace bubblesim
