// \brief The typed scene: everything a run needs, parsed and checked from JSON
// (docs/scene-format.md). Vectors hold `dimension` meaningful components; z is 0 in 2D. The
// defaults below are core/scene/parameters.h's; the parser sets every field.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/flow/flow_views.h"
#include "core/scene/parameters.h"

namespace bubblesim {

using Point = std::array<double, 3>;

enum class PhaseKind { kLiquid, kGas };

struct Phase {
  std::string name;
  PhaseKind kind = PhaseKind::kLiquid;
  double density = 1000.0;                      // kg/m^3
  double viscosity = param::kViscosity.number;  // dynamic, Pa·s; 0 = inviscid (no viscosity stage)
};

// Initial shape of a region, built from primitives (signed distance in core/regions/shape_sdf).
struct Shape {
  enum class Kind { kSphere, kBox, kHalfSpace, kEllipsoid, kUnion, kDifference, kIntersection };
  Kind kind = Kind::kSphere;
  Point center{};  // sphere, ellipsoid
  double radius = 0.0;
  // Sphere with a shape mode (mode_n > 0): r(θ) = R(1 + ε cos nθ) in 2D, R(1 + ε P_n(cos θ)) in
  // 3D, θ the angle from mode_axis (unit).
  int mode_n = 0;
  double mode_amplitude = 0.0;
  Point mode_axis{1.0, 0.0, 0.0};
  // Ellipsoid: semi_axes[k] along axes[k], a unit vector in the scene frame (rotation applied).
  Point semi_axes{};
  std::array<Point, 3> axes{{{1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, {0.0, 0.0, 1.0}}};
  Point min{};  // box
  Point max{};
  Point point{};                // half-space: the region is {x : (x - point)·normal <= 0}
  Point normal{};               // unit, points out of the region
  std::vector<Shape> children;  // union: all; difference: first minus the rest; intersection
};

struct RegionSpec {
  std::string name;
  int phase = 0;  // index into Scene::phases
  Shape shape;    // unused for the ambient region
};

enum class BoundaryKind { kWallNoSlip, kWallFreeSlip, kOpen };

enum class TrackerKind { kMlsls, kLevelSet };
// In kLevelSetCurvatureNames' order.
enum class LevelSetCurvatureScheme { kCentralDifferences, kHeightFunctions };

struct DomainSpec {
  Point origin{};
  Point size{};
  std::array<int, 3> resolution{1, 1, 1};
  double dx = 1.0;
};

struct TimeSpec {
  double fps = param::kFps.number;
  int frames = static_cast<int>(param::kFrames.number);
  double cfl = param::kCfl.number;  // advective CFL number (particle motion per substep in cells)
  int max_substeps = static_cast<int>(param::kMaxSubsteps.number);
};

struct OutputSpec {
  std::string folder;  // empty: chosen by the CLI
  std::string prefix = param::kOutputPrefix.text;
  bool z_up = false;  // /output/up_axis "z": the frames' world z is the scene's y
  bool surface = param::kGridSurface.number != 0.0;
  bool regions = param::kGridRegions.number != 0.0;
  bool velocity = param::kGridVelocity.number != 0.0;
  bool particles = param::kGridParticles.number != 0.0;
  bool region_ids = param::kGridRegionIds.number != 0.0;  // χ_G, to <prefix>_regions.NNNN.vdb
};

// A velocity field u(x, y, z, t) given as muparser expressions (core/scene/velocity_expression.h).
struct VelocityFieldSpec {
  // u_x, u_y, u_z; "0" when not given
  std::array<std::string, 3> expressions{param::kVelocityExpression.text,
                                         param::kVelocityExpression.text,
                                         param::kVelocityExpression.text};
  std::array<std::string, 3> pointers;  // JSON pointer of each expression
};

struct VelocitySpec {
  // Kinematic scene: u_G is set from this every substep; the flow is not solved.
  std::optional<VelocityFieldSpec> prescribed;
  // Dynamic scene: u_G at t = 0, then the flow evolves.
  std::optional<VelocityFieldSpec> initial;
};

// Topology changes (docs/method.md §4 step 4).
struct TopologySpec {
  bool split = param::kTopologySplit.number != 0.0;
  int min_fragment_cells = static_cast<int>(param::kMinFragmentCells.number);
  bool merge_liquids = param::kMergeLiquids.number != 0.0;
  double burst_after = param::kBurstAfter.number;  // s under the free surface; 0: never
};

// A scripted event (/events/i) at the first substep of `frame`: regions merge[0] and merge[1]
// (scene names, the ambient's included) become one, the lower region id kept; or, with
// `smallest`, the smallest gas bubble then merges with the bubble it touches most. The parser
// writes a repeating event ("every") as one EventSpec per frame it fires in.
struct EventSpec {
  int frame = 1;
  bool smallest = false;
  std::array<std::string, 2> merge;  // empty with `smallest`
  std::string pointer;               // "/events/i", for messages
};

// A bubble emitter (/emitters/i, docs/scene-format.md "emitters"): from `start` until `stop` it
// releases `rate` bubbles per second of the gas phase `phase`, bubble k (k = 0, 1, ...) due at
// start + k / rate. Each is a sphere (a circle in 2D) of radius uniform in [radius_min,
// radius_max] centred uniformly in the box [min, max], placed only where it lies inside one
// liquid region with a margin (cpu/sources/bubble_insertion.h), and becomes region "<name>.<n>".
// A bubble keeps this many cells between its surface and any other region or the domain's
// walls when it forms, so that it starts as one whole region inside one liquid.
constexpr double kEmitterClearanceCells = 2.0;

struct EmitterSpec {
  std::string name;
  int phase = 0;  // index into Scene::phases, a gas
  Point min{}, max{};
  double rate = 1.0;  // bubbles per second
  double radius_min = 0.0, radius_max = 0.0;
  double start = 0.0, stop = 0.0;  // s; stop defaults to the end of the run
  std::string pointer;             // "/emitters/i", for messages and events
};

// A liquid source (/sources/i, docs/scene-format.md "sources"): from `start` until `stop`
// liquid enters the domain through the disk (a segment in 2D) of radius `radius` about `centre`
// on side (`axis`, `side`) at `speed`, normal to the side; it joins region `region` (a liquid
// region of the scene). The nozzle, the cylinder of kNozzleDepthCells cells behind the disk, is
// kept full of that liquid (cpu/sources/liquid_sources.h).
constexpr double kNozzleDepthCells = 2.0;

struct SourceSpec {
  std::string name;
  int region = 1;                  // region id (1 = /regions/0), a liquid
  int axis = 1, side = 1;          // the side of the box: axis, 0 low / 1 high
  Point centre{};                  // on the side: centre[axis] is the side's coordinate
  double radius = 0.0;             // m
  double speed = 0.0;              // m/s, into the domain
  double start = 0.0, stop = 0.0;  // s; stop defaults to the end of the run
  std::string pointer;             // "/sources/i", for messages
};

// /interfacial_flow (docs/scene-format.md "interfacial_flow"): the film particles L seeded on
// every interface at the start.
inline constexpr double kGasConstant = 8.314462618;  // R̄, J/(mol K) (CODATA 2018, exact)

struct InterfacialFlowSpec {
  double thickness = 0.0;   // η₀, m
  double surfactant = 0.0;  // Γ₀, mol/m²
  double spacing = 0.0;     // between film particles, cells
  double temperature = 0.0;  // T, K: the Marangoni stress R̄T∇Γ
  double density = 0.0;      // ρ of the film's liquid, kg/m³

  double rt() const { return kGasConstant * temperature; }  // R̄T, J/mol
};

// The enums' first values are param::kTrackerNames' and kAdvectionNames' first, the defaults.
struct MethodSpec {
  TrackerKind tracker = TrackerKind::kMlsls;
  AdvectionScheme advection = AdvectionScheme::kMacCormack;
  double pressure_tolerance = param::kPressureTolerance.number;  // also the viscosity solve's
  int pressure_max_iterations = static_cast<int>(param::kPressureMaxIterations.number);
  LevelSetCurvatureScheme levelset_curvature = LevelSetCurvatureScheme::kCentralDifferences;
  // levelset tracker: φ_i shifted to V0 every substep (cpu/tracking/levelset_stages.cpp)
  bool levelset_volume_correction = param::kLevelSetVolumeCorrection.number != 0.0;
  double band_cells = param::kNarrowBand.number;  // narrow band r_N in cells (docs/method.md §2)
  bool volume_control = param::kVolumeControl.number != 0.0;  // Kim et al. 2007, per region
  // MLSLS tracker (docs/method.md §3–4): n_seed, r_MLS and r_RM (cells); the dimension's
  // defaults are set by the parser (these: Scene's default dimension, 3).
  int particles_per_cell = defaultParticlesPerCell(3);
  double mls_radius = param::kMlsRadius.number;
  double removal_radius = defaultRemovalRadius(defaultParticlesPerCell(3), 3);
  int min_neighbours = static_cast<int>(param::kMinNeighbours.number);  // spray rule
  double max_surface_offset = defaultMaxSurfaceOffset(3);               // cells; 0: off
  bool volume_correction = param::kVolumeCorrection.number != 0.0;      // particles to V0
  TopologySpec topology;
};

struct Scene {
  std::string name;  // from the file name, or "default"
  int dimension = 3;
  DomainSpec domain;
  TimeSpec time;
  Point gravity{};
  std::vector<Phase> phases;
  double surface_tension = param::kSurfaceTension.number;  // γ0, N/m
  RegionSpec ambient;  // region 0: everything no other region covers
  std::vector<RegionSpec> regions;
  // boundary[axis][0] is the low side (x-), boundary[axis][1] the high side (x+).
  std::array<std::array<BoundaryKind, 2>, 3> boundary{};
  VelocitySpec velocity;
  OutputSpec output;
  MethodSpec method;
  std::vector<EventSpec> events;      // in frame order
  std::vector<EmitterSpec> emitters;  // in scene order
  std::vector<SourceSpec> sources;    // in scene order
  std::optional<InterfacialFlowSpec> interfacial_flow;  // absent: no film particles
  std::uint64_t seed = static_cast<std::uint64_t>(param::kSeed.number);
  std::string quality = param::kQuality.text;  // the preset that filled the method/time defaults

  nlohmann::json resolved;  // the scene with every default filled in
  std::string hash;         // 16 hex digits of FNV-1a over resolved.dump()

  // Region table order: 0 = ambient, then `regions` in scene order.
  int regionCount() const { return 1 + static_cast<int>(regions.size()); }
  const RegionSpec& region(int id) const { return id == 0 ? ambient : regions[id - 1]; }
  const Phase& phaseOf(int id) const { return phases[region(id).phase]; }
};

// Letters, digits, '_', '-' and '.': names that become grid names and file names.
bool isPortableChar(char c);

const char* toString(PhaseKind k);
const char* toString(BoundaryKind k);
const char* toString(TrackerKind k);
const char* toString(AdvectionScheme k);

}  // namespace bubblesim
