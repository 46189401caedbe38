// \brief Writes one frame as an OpenVDB file <prefix>.<frame:04d>.vdb (docs/architecture.md
// "OpenVDB output conventions"): `surface` and optional per-region level sets (GRID_LEVEL_SET,
// background 3·dx, voxel (i,j,k) at the centre of cell (i,j,k), one shared transform; 2D scenes
// fill the k = 0 layer) and optional collocated `vel`; with `grids.particles` the MLSLS particles
// go to <prefix>_particles.<frame:04d>.vdb (core/io/particle_points.h), with `grids.region_ids`
// χ_G to <prefix>_regions.<frame:04d>.vdb (an Int32Grid "region"), and with /interfacial_flow
// the film particles to <prefix>_film.<frame:04d>.vdb (core/io/film_points.h). Each file is written to a
// hidden temporary file, re-opened to verify, then renamed into place.
#pragma once

#include <cstddef>
#include <memory>
#include <string>

#include <vector>

#include "core/grid/mac_field.h"
#include "core/particles/film_particles.h"
#include "core/particles/particle_set.h"
#include "core/regions/interface_state.h"
#include "core/scene/scene.h"

namespace bubblesim {

struct FrameInfo {
  int frame = 0;
  double time = 0.0;
  std::string scene_name;
  std::string scene_hash;
};

template <int D>
class FrameWriter {
 public:
  FrameWriter(std::string folder, const OutputSpec& spec, const Grid<D>& grid);
  ~FrameWriter();

  static std::string fileName(const std::string& prefix, int frame);
  std::string pathFor(int frame) const;
  std::string particlesPathFor(int frame) const;  // written only with spec.particles
  std::string regionIdsPathFor(int frame) const;  // written only with spec.region_ids
  std::string filmPathFor(int frame) const;       // written only when given a film

  // Returns the frame file's path; throws IoError naming the file on any failure (no partial
  // file left). `particles` (per region id) are written only with spec.particles, `film` (the
  // interfacial flow's particles) to filmPathFor() when not null.
  std::string write(const InterfaceState<D>& interfaces, const MacField<D>& velocity,
                    const std::vector<ParticleSet<D>>& particles, const FrameInfo& info,
                    const FilmParticles<D>* film = nullptr) const;

 private:
  struct Impl;
  std::string folder_;
  OutputSpec spec_;
  Grid<D> grid_;
  std::unique_ptr<Impl> impl_;
};

// The size of the frame file write() makes of `interfaces`, from the narrow-band voxel counts of
// the grids it stores (|φ| < 3·dx; `vel` over every cell, as a flow can move all of it) and their
// 8³ leaf nodes; values are counted uncompressed, so Blosc usually makes the file smaller. With
// spec.particles the particle file is included: `particles_per_cell` (n_seed) points in every
// cell a region's interface crosses (an estimate: the foam example's frame 1 writes 1.3x less).
struct FrameSizeEstimate {
  int grids = 0;
  std::size_t voxels = 0;  // active voxels, all level-set and velocity grids
  std::size_t points = 0;  // particles
  std::size_t leaves = 0;  // leaf nodes, all grids
  double bytes = 0.0;
};

template <int D>
FrameSizeEstimate estimateFrameSize(const InterfaceState<D>& interfaces, const OutputSpec& spec,
                                    int particles_per_cell, const Grid<D>& grid);

// The version string written into every file's metadata.
const char* bubblesimVersion();

}  // namespace bubblesim
