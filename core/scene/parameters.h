// \brief One declaration per scene parameter (issue #14): its JSON pointer, type, default and
// range. The parser reads defaults and range checks from here, the solver settings take their
// defaults from here, and tests/unit/test_parameters.cpp checks that
// configs/schema/scene.schema.json states the same defaults and ranges (and no others).
// Plain constexpr data without JSON, so nvcc compiles it (core/flow/poisson_solver.h).
#pragma once

#include <cmath>

namespace bubblesim {

enum class ParameterType { kNumber, kInteger, kBoolean, kString, kArray };

struct ParameterBound {
  bool present = false;
  double value = 0.0;
  bool open = false;  // the bound itself is excluded (JSON Schema's exclusiveMinimum/Maximum)
};

struct Parameter {
  const char* pointer = "";  // JSON pointer; "*" stands for any key or index
  ParameterType type = ParameterType::kNumber;
  bool has_default = false;  // false: required, or a default the parser computes (see below)
  double number = 0.0;       // the default of a number, integer or boolean (1 = true)
  const char* text = "";     // the default of a string; an array's default is []
  ParameterBound minimum, maximum;
  const char* const* options = nullptr;  // a string's allowed values, in the order errors list
  int option_count = 0;
  bool interval = false;  // range errors read "must be within [lo, hi]" + note
  const char* note = "";  // appended to the error of the maximum or of the interval
  const char* description = "";

  // The builders of the declarations below: a copy with one or two fields set. (Written out,
  // not through a member template: clang does not instantiate one in time for a constant
  // expression at namespace scope.)
  constexpr Parameter defaultsTo(double v) const {
    Parameter p = *this;
    p.has_default = true;
    p.number = v;
    return p;
  }
  constexpr Parameter defaultsTo(const char* v) const {
    Parameter p = *this;
    p.has_default = true;
    p.text = v;
    return p;
  }
  constexpr Parameter atLeast(double v) const { return bounded(true, {true, v, false}); }
  constexpr Parameter above(double v) const { return bounded(true, {true, v, true}); }
  constexpr Parameter atMost(double v) const { return bounded(false, {true, v, false}); }
  constexpr Parameter below(double v) const { return bounded(false, {true, v, true}); }
  template <int N>
  constexpr Parameter oneOf(const char* const (&values)[N]) const {
    Parameter p = *this;
    p.options = &values[0];
    p.option_count = N;
    return p;
  }
  // Range errors as one interval, "must be within [lo, hi]" + note, not one bound at a time.
  constexpr Parameter asInterval(const char* range_note) const {
    Parameter p = withNote(range_note);
    p.interval = true;
    return p;
  }
  // [lo, hi] as a physical range in SI units: beyond it the solve's arithmetic loses its meaning
  // (a density of 1e-300 or a gravity of 1e300 ran into NaN residuals instead of a message).
  constexpr Parameter physical(double lo, double hi, bool open_below = false) const {
    return (open_below ? above(lo) : atLeast(lo))
        .atMost(hi)
        .asInterval(
            " (a physical range in SI units; beyond it the solve's numbers lose their meaning)");
  }
  constexpr Parameter withNote(const char* range_note) const {
    Parameter p = *this;
    p.note = range_note;
    return p;
  }

 private:
  constexpr Parameter bounded(bool lower, ParameterBound bound) const {
    Parameter p = *this;
    (lower ? p.minimum : p.maximum) = bound;
    return p;
  }
};

constexpr Parameter declare(const char* pointer, ParameterType type, const char* description) {
  Parameter p;
  p.pointer = pointer;
  p.type = type;
  p.description = description;
  return p;
}

// The largest integer a scene may give (beyond it: "is out of the integer range").
inline constexpr double kIntegerLimit = 2e9;

// An integer, at most kIntegerLimit.
constexpr Parameter declareInteger(const char* pointer, const char* description) {
  return declare(pointer, ParameterType::kInteger, description).atMost(kIntegerLimit);
}

namespace param {

using T = ParameterType;

inline constexpr const char* kQualityNames[] = {"production", "preview", "validation"};
inline constexpr const char* kBoundaryNames[] = {"wall_no_slip", "wall_free_slip", "open"};
inline constexpr const char* kTrackerNames[] = {"mlsls", "levelset"};
inline constexpr const char* kUpAxisNames[] = {"y", "z"};
inline constexpr const char* kAdvectionNames[] = {"maccormack", "semi_lagrangian"};
inline constexpr const char* kLevelSetCurvatureNames[] = {"central_differences",
                                                          "height_functions"};

// Top level.
inline constexpr Parameter kSeed = declareInteger("/seed", "random seed").defaultsTo(1).atLeast(0);
inline constexpr Parameter kQuality =
    declare("/quality", T::kString, "preset for the method and time keys left out")
        .defaultsTo("production")
        .oneOf(kQualityNames);
inline constexpr Parameter kSurfaceTension =
    declare("/surface_tension", T::kNumber, "gamma_0, N/m").defaultsTo(0.0).physical(0, 1e6);
inline constexpr Parameter kGravity =
    declare("/gravity/*", T::kNumber, "gravity component, m/s^2").physical(-1e6, 1e6);
inline constexpr Parameter kRegions =
    declare("/regions", T::kArray, "regions 1, 2, ... (region 0 is the ambient)").defaultsTo("[]");

// Domain. More than 1e9 cells along one axis would overflow int (and no machine holds such a
// grid).
inline constexpr Parameter kDomainSize =
    declare("/domain/size/*", T::kNumber, "edge length, m").physical(1e-9, 1e9);
// One integer: cells along x (the parser checks each axis's cells against kResolutionPerAxis).
inline constexpr Parameter kResolution =
    declareInteger("/domain/resolution", "cells along x").atLeast(1);
inline constexpr Parameter kResolutionPerAxis =
    declareInteger("/domain/resolution/*", "cells along one axis").atLeast(1).atMost(1e9);

// Time.
inline constexpr Parameter kFps =
    declare("/time/fps", T::kNumber, "frames per second of simulated time")
        .defaultsTo(24.0)
        .physical(1e-6, 1e9);
inline constexpr Parameter kFrames =
    declareInteger("/time/frames", "frames to simulate").defaultsTo(48).atLeast(1);
// CFL <= 2 keeps particle motion per substep below r_N/2 (docs/method.md §2).
inline constexpr Parameter kCfl =
    declare("/time/cfl", T::kNumber, "advective CFL number")
        .defaultsTo(1.0)
        .atLeast(0.01)
        .atMost(2)
        .asInterval(
            " (particle motion per substep must stay below r_N/2 = 2 cells; below 0.01 a frame "
            "would be nearly all substeps)");
inline constexpr Parameter kMaxSubsteps =
    declareInteger("/time/max_substeps", "most substeps in one frame").defaultsTo(64).atLeast(1);

// Phases and regions.
inline constexpr Parameter kDensity =
    declare("/phases/*/density", T::kNumber, "density, kg/m^3").physical(1e-6, 1e8);
inline constexpr Parameter kViscosity =
    declare("/phases/*/viscosity", T::kNumber, "dynamic viscosity, Pa s; 0 = inviscid")
        .defaultsTo(0.0)
        .physical(0, 1e8);
inline constexpr Parameter kAmbientName =
    declare("/ambient/name", T::kString, "region 0's name").defaultsTo("ambient");
inline constexpr Parameter kRadius =
    declare("/regions/*/shape/radius", T::kNumber, "sphere or circle radius, m").above(0);
inline constexpr Parameter kSemiAxes =
    declare("/regions/*/shape/semi_axes/*", T::kNumber, "ellipsoid semi-axis, m").above(0);
inline constexpr Parameter kModeNumber =
    declareInteger("/regions/*/shape/mode/n", "shape mode number n of a sphere or circle")
        .atLeast(2)
        .atMost(64);
inline constexpr Parameter kModeAmplitude =
    declare("/regions/*/shape/mode/amplitude", T::kNumber, "shape mode amplitude ε (of R)")
        .atLeast(-0.5)
        .atMost(0.5)
        .asInterval(" (a fraction of the radius)");

// Velocity (only when the block is given) and boundary.
inline constexpr Parameter kVelocityExpression =
    declare("/velocity/*/*", T::kString, "u_a(x, y, z, t), a muparser expression").defaultsTo("0");
inline constexpr Parameter kBoundary =
    declare("/boundary/*", T::kString, "boundary condition of one domain side")
        .defaultsTo("wall_no_slip")
        .oneOf(kBoundaryNames);

// Output.
inline constexpr Parameter kOutputFolder =
    declare("/output/folder", T::kString, "output folder; empty: chosen by the CLI").defaultsTo("");
inline constexpr Parameter kOutputPrefix =
    declare("/output/prefix", T::kString, "frame file name prefix").defaultsTo("frame");
// The frames' up axis: the scene's y (Houdini's convention), or z for Z-up tools (Blender), by
// a rotation in the frames' transform (docs/rendering.md).
inline constexpr Parameter kUpAxis =
    declare("/output/up_axis", T::kString, "which world axis the scene's y becomes in the frames")
        .defaultsTo("y")
        .oneOf(kUpAxisNames);
inline constexpr Parameter kGridSurface =
    declare("/output/grids/surface", T::kBoolean, "merged liquid surface").defaultsTo(1);
inline constexpr Parameter kGridRegions =
    declare("/output/grids/regions", T::kBoolean, "one level set per region").defaultsTo(0.0);
inline constexpr Parameter kGridVelocity =
    declare("/output/grids/velocity", T::kBoolean, "cell-centred velocity").defaultsTo(0.0);
inline constexpr Parameter kGridParticles =
    declare("/output/grids/particles", T::kBoolean, "MLSLS particles").defaultsTo(0.0);
inline constexpr Parameter kGridRegionIds =
    declare("/output/grids/region_ids", T::kBoolean, "the region id of every cell (chi_G)")
        .defaultsTo(0.0);

// Method. The paper's tracker is the default (issue #4, docs/validation.md).
inline constexpr Parameter kTracker = declare("/method/tracker", T::kString, "interface tracker")
                                          .defaultsTo("mlsls")
                                          .oneOf(kTrackerNames);
inline constexpr Parameter kAdvection =
    declare("/method/advection", T::kString, "velocity advection scheme")
        .defaultsTo("maccormack")
        .oneOf(kAdvectionNames);
// The levelset tracker's interface curvature (docs/method.md §5): ∇·(∇φ/|∇φ|) by central
// differences (the paper's appendix-E baseline), or from the heights of the zero set
// (cpu/tracking/height_function_curvature.h: issue #18's oscillating drop).
inline constexpr Parameter kLevelSetCurvature =
    declare("/method/levelset/curvature", T::kString, "levelset tracker's curvature scheme")
        .defaultsTo("central_differences")
        .oneOf(kLevelSetCurvatureNames);
inline constexpr Parameter kLevelSetVolumeCorrection =
    declare("/method/levelset/volume_correction", T::kBoolean,
            "each region's level set shifted to its rest volume every substep")
        .defaultsTo(0.0);
// r_N (docs/method.md §2).
inline constexpr Parameter kNarrowBand =
    declare("/method/narrow_band", T::kNumber, "narrow band half-width r_N, cells")
        .defaultsTo(4.0)
        .atLeast(3)
        .atMost(8)
        .asInterval(" cells (paper: 4)");
inline constexpr Parameter kVolumeControl =
    declare("/method/volume_control", T::kBoolean, "Kim et al. 2007 divergence source per region")
        .defaultsTo(1);
// MLSLS (docs/method.md §3-4): n_seed, r_MLS, r_RM.
inline constexpr Parameter kParticlesPerCell =
    declareInteger("/method/mlsls/particles_per_cell", "n_seed; default defaultParticlesPerCell()")
        .atLeast(2);
inline constexpr Parameter kMlsRadius =
    declare("/method/mlsls/mls_radius", T::kNumber, "r_MLS, cells")
        .defaultsTo(2.0)
        .atLeast(1)
        .atMost(4)
        .asInterval(" cells (paper: 2)");
inline constexpr Parameter kRemovalRadius =
    declare("/method/mlsls/removal_radius", T::kNumber,
            "r_RM, cells; default defaultRemovalRadius()")
        .above(0)
        .below(1)
        .asInterval(" cells (default: half the seeding spacing)");
// Spray and contacts (docs/method.md §4), opt-in: a particle with fewer same-facing neighbours
// within r_MLS than this is removed before reseeding; its fit is degenerate and claims cells of
// debris (6 is what the extremes study measured).
inline constexpr Parameter kMinNeighbours =
    declareInteger("/method/mlsls/min_neighbours", "same-facing neighbours a particle needs")
        .defaultsTo(0.0)
        .atLeast(0)
        .atMost(64);
// Departure (docs/method.md §4): a crowded particle farther than this from the surface of its
// own MLS fit has left the interface (a converging surface flow at a rear stagnation point piles
// particles into a cloud cells thick); it is removed after reseeding. 0 keeps every particle.
inline constexpr Parameter kMaxSurfaceOffset =
    declare("/method/mlsls/max_surface_offset", T::kNumber,
            "largest distance of a crowded particle from its own MLS surface, cells; default "
            "defaultMaxSurfaceOffset()")
        .atLeast(0)
        .atMost(1)
        .asInterval(" cells (0: off)");
// Opt-in: each region's particles move along their normals to hold its volume at V0
// (docs/method.md §4).
inline constexpr Parameter kVolumeCorrection =
    declare("/method/mlsls/volume_correction", T::kBoolean,
            "particles moved along their normals to the region's rest volume")
        .defaultsTo(0.0);
// Topology (docs/method.md §4 step 4): pieces of a region become regions, pieces under
// min_fragment_cells cells are removed as unresolved, liquids of one phase merge on contact.
// split is opt-in: a filament the mlsls particles still resolve breaks into pieces of χ_G (the
// vortex in a box lost a third of its area at 64² with it on, docs/validation.md).
inline constexpr Parameter kTopologySplit =
    declare("/method/topology/split", T::kBoolean, "connected pieces of a region become regions")
        .defaultsTo(0.0);
inline constexpr Parameter kMinFragmentCells =
    declareInteger("/method/topology/min_fragment_cells",
                   "a smaller piece is removed as unresolved, not made a region")
        .defaultsTo(4)
        .atLeast(1);
inline constexpr Parameter kMergeLiquids =
    declare("/method/topology/merge_liquids", T::kBoolean,
            "regions of the same liquid phase merge where they touch")
        .defaultsTo(1);
// A bubble under the free surface bursts into the gas ambient after this long (s; 0: never),
// while no thin-film model decides when its cap ruptures.
inline constexpr Parameter kBurstAfter =
    declare("/method/topology/burst_after", T::kNumber,
            "seconds a bubble spends under the free surface before it bursts; 0: never")
        .defaultsTo(0.0)
        .physical(0, 1e6);
// Scripted events (docs/scene-format.md "events"): merge two named regions at a frame's start.
inline constexpr Parameter kEvents =
    declare("/events", T::kArray, "scripted topology events").defaultsTo("[]");
inline constexpr Parameter kEventFrame =
    declareInteger("/events/*/frame", "the frame at whose first substep the event happens")
        .atLeast(1);
inline constexpr Parameter kEventEvery =
    declareInteger("/events/*/every", "frames between the repeats of a \"smallest\" merge")
        .atLeast(1);
// Bubble emitters (docs/scene-format.md "emitters").
inline constexpr Parameter kEmitters =
    declare("/emitters", T::kArray, "bubble emitters").defaultsTo("[]");
inline constexpr Parameter kEmitterRate =
    declare("/emitters/*/rate", T::kNumber, "bubbles per second").physical(0, 1e6, true);
inline constexpr Parameter kEmitterRadius =
    declare("/emitters/*/radius", T::kNumber, "the bubbles' radius, m").above(0);
inline constexpr Parameter kEmitterRadiusRange =
    declare("/emitters/*/radius/*", T::kNumber, "[smallest, largest] radius, m").above(0);
inline constexpr Parameter kEmitterStart =
    declare("/emitters/*/start", T::kNumber, "time of the first bubble, s")
        .defaultsTo(0.0)
        .physical(0, 1e9);
// Its default, the end of the run, is computed by the parser.
inline constexpr Parameter kEmitterStop =
    declare("/emitters/*/stop", T::kNumber, "no bubble is due from this time on, s")
        .physical(0, 1e9);
// Liquid sources (docs/scene-format.md "sources").
inline constexpr Parameter kSources =
    declare("/sources", T::kArray, "liquid sources (jets)").defaultsTo("[]");
inline constexpr Parameter kSourceRadius =
    declare("/sources/*/radius", T::kNumber, "the inflow disk's radius (2D: half-width), m")
        .above(0);
inline constexpr Parameter kSourceSpeed =
    declare("/sources/*/speed", T::kNumber, "inflow speed, normal to the side, m/s")
        .physical(0, 1e6, true);
inline constexpr Parameter kSourceStart =
    declare("/sources/*/start", T::kNumber, "time the inflow starts, s")
        .defaultsTo(0.0)
        .physical(0, 1e9);
// Its default, the end of the run, is computed by the parser.
inline constexpr Parameter kSourceStop =
    declare("/sources/*/stop", T::kNumber, "time the inflow stops, s").physical(0, 1e9);
// The interfacial flow's film (docs/scene-format.md "interfacial_flow").
inline constexpr Parameter kFilmThickness =
    declare("/interfacial_flow/thickness", T::kNumber, "initial film thickness eta_0, m")
        .defaultsTo(1e-6)
        .physical(0, 1, true);
inline constexpr Parameter kFilmSurfactant =
    declare("/interfacial_flow/surfactant", T::kNumber,
            "initial surfactant concentration Gamma_0, mol/m^2")
        .defaultsTo(0.0)
        .physical(0, 1);
inline constexpr Parameter kFilmSpacing =
    declare("/interfacial_flow/spacing", T::kNumber, "film particle spacing, cells")
        .defaultsTo(0.5)
        .atLeast(0.1)
        .atMost(2);
inline constexpr Parameter kFilmTemperature =
    declare("/interfacial_flow/temperature", T::kNumber, "film temperature T (R T Gamma), K")
        .defaultsTo(293.15)
        .physical(0, 1e4, true);
inline constexpr Parameter kFilmDensity =
    declare("/interfacial_flow/density", T::kNumber, "density of the film's liquid, kg/m^3")
        .defaultsTo(1000.0)
        .physical(1e-6, 1e8);
// Also the viscosity solve's tolerance and iteration limit (cpu/flow/viscosity.h).
inline constexpr Parameter kPressureTolerance =
    declare("/method/pressure/tolerance", T::kNumber, "relative residual at which the solve stops")
        .defaultsTo(1e-6)
        .atLeast(1e-14)
        .below(1)
        .asInterval(" (relative residual; below 1e-14 double precision cannot reach it)");
inline constexpr Parameter kPressureMaxIterations =
    declareInteger("/method/pressure/max_iterations", "most solver iterations")
        .defaultsTo(500)
        .atLeast(1);

}  // namespace param

// Every declaration above, in the order the parser reads them.
inline constexpr const Parameter* kParameters[] = {
    &param::kSeed,
    &param::kQuality,
    &param::kSurfaceTension,
    &param::kGravity,
    &param::kRegions,
    &param::kDomainSize,
    &param::kResolution,
    &param::kResolutionPerAxis,
    &param::kFps,
    &param::kFrames,
    &param::kCfl,
    &param::kMaxSubsteps,
    &param::kDensity,
    &param::kViscosity,
    &param::kAmbientName,
    &param::kRadius,
    &param::kSemiAxes,
    &param::kModeNumber,
    &param::kModeAmplitude,
    &param::kVelocityExpression,
    &param::kBoundary,
    &param::kOutputFolder,
    &param::kOutputPrefix,
    &param::kUpAxis,
    &param::kGridSurface,
    &param::kGridRegions,
    &param::kGridVelocity,
    &param::kGridParticles,
    &param::kGridRegionIds,
    &param::kTracker,
    &param::kAdvection,
    &param::kLevelSetCurvature,
    &param::kLevelSetVolumeCorrection,
    &param::kNarrowBand,
    &param::kVolumeControl,
    &param::kParticlesPerCell,
    &param::kMlsRadius,
    &param::kRemovalRadius,
    &param::kMinNeighbours,
    &param::kMaxSurfaceOffset,
    &param::kVolumeCorrection,
    &param::kTopologySplit,
    &param::kMinFragmentCells,
    &param::kMergeLiquids,
    &param::kBurstAfter,
    &param::kPressureTolerance,
    &param::kPressureMaxIterations,
    &param::kEvents,
    &param::kEventFrame,
    &param::kEventEvery,
    &param::kEmitters,
    &param::kEmitterRate,
    &param::kEmitterRadius,
    &param::kEmitterRadiusRange,
    &param::kEmitterStart,
    &param::kEmitterStop,
    &param::kSources,
    &param::kSourceRadius,
    &param::kSourceSpeed,
    &param::kSourceStart,
    &param::kSourceStop,
    &param::kFilmThickness,
    &param::kFilmSurfactant,
    &param::kFilmSpacing,
    &param::kFilmTemperature,
    &param::kFilmDensity,
};

// The defaults that depend on the scene. n_seed: 8 along a 2D interface, 16 on a 3D one.
constexpr int defaultParticlesPerCell(int dimension) {
  return dimension == 2 ? 8 : 16;
}

// r_RM is not given by the paper: half the mean spacing of n_seed particles per cell (0.0625 in
// 2D, 0.125 in 3D with the default n_seed), so removal thins clusters without undoing seeding.
inline double defaultRemovalRadius(int particles_per_cell, int dimension) {
  const double spacing = 1.0 / std::pow(particles_per_cell, 1.0 / (dimension - 1));
  return 0.5 * spacing;
}

// The off-surface rule is on in 3D only: there it takes the rear spike of a rising bubble away
// (docs/rendering.md); in 2D, where the rear's surface flow converges along one direction
// only, it made the extremes study's contacts and swirl worse (docs/validation.md).
constexpr double defaultMaxSurfaceOffset(int dimension) {
  return dimension == 3 ? 0.25 : 0.0;
}

}  // namespace bubblesim
