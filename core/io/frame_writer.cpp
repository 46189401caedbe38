#include "core/io/frame_writer.h"

#include <cerrno>

#include <array>
#include <cstdio>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <openvdb/openvdb.h>
#include <openvdb/tools/SignedFloodFill.h>

#include "core/io/atomic_file.h"
#include "core/io/disk_space.h"
#include "core/io/film_points.h"
#include "core/io/io_error.h"
#include "core/io/particle_points.h"
#include "core/io/up_axis.h"
#include "core/io/vdb_structure.h"

#ifndef BUBBLESIM_VERSION
#define BUBBLESIM_VERSION "0.0.0"
#endif

namespace bubblesim {

const char* bubblesimVersion() {
  return BUBBLESIM_VERSION;
}

namespace {

// Calls f(c) for every cell lo <= c < hi, x fastest.
template <int D, typename F>
void forEachCell(const Index<D>& lo, const Index<D>& hi, F&& f) {
  for (int a = 0; a < D; ++a)
    if (lo[a] >= hi[a]) return;
  Index<D> c = lo;
  while (true) {
    f(c);
    int a = 0;
    for (; a < D; ++a) {
      if (++c[a] < hi[a]) break;
      c[a] = lo[a];
    }
    if (a == D) return;
  }
}

template <int D>
openvdb::Coord toCoord(const Index<D>& c) {
  return openvdb::Coord(c[0], c[1], D == 3 ? c[D - 1] : 0);
}

// Level-set grid from a value function over cells; voxels with |φ| < 3·dx are active.
template <int D, typename Value>
openvdb::FloatGrid::Ptr levelSetGrid(const std::string& name, const Grid<D>& grid,
                                     const openvdb::math::Transform::Ptr& transform,
                                     const Index<D>& lo, const Index<D>& hi, Value&& value) {
  const float background = static_cast<float>(3.0 * grid.dx());
  openvdb::FloatGrid::Ptr out = openvdb::FloatGrid::create(background);
  out->setName(name);
  out->setGridClass(openvdb::GRID_LEVEL_SET);
  out->setTransform(transform);
  auto accessor = out->getAccessor();
  forEachCell<D>(lo, hi, [&](const Index<D>& c) {
    const float v = value(c);
    if (std::abs(v) < background) accessor.setValue(toCoord<D>(c), v);
  });
  openvdb::tools::signedFloodFill(out->tree());
  return out;
}

// Counts the voxels and leaf nodes of one grid for estimateFrameSize(): the cells [lo, hi) for
// which `active` holds.
template <int D>
class GridCount {
 public:
  explicit GridCount(const Grid<D>& grid) {
    for (int a = 0; a < D; ++a) leaf_res_[a] = (grid.resolution()[a] + kLeafDim - 1) / kLeafDim;
  }
  template <typename Active>
  void add(const Index<D>& lo, const Index<D>& hi, Active&& active, FrameSizeEstimate& total,
           double value_bytes) {
    const auto [voxels, leaves] = count(lo, hi, active);
    total.grids += 1;
    total.voxels += voxels;
    total.leaves += leaves;
    total.bytes += kGridBytes + static_cast<double>(voxels) * value_bytes +
                   static_cast<double>(leaves) * kLeafBytes;
  }

  // The particle file: n_seed points in each cell the interface of a region crosses
  // (|φ_i| < Δx/2; an estimate: removal thins them, seeding draws within Δx), position, normal
  // and region id each, in one point grid (leaves shared by two regions count twice).
  void addParticles(const InterfaceState<D>& interfaces, int particles_per_cell, double dx,
                    FrameSizeEstimate& total) {
    const float near = static_cast<float>(0.5 * dx);
    std::size_t points = 0, leaves = 0;
    for (const RegionalLevelSet<D>& phi : interfaces.phi) {
      const auto [cells, region_leaves] = count(
          phi.lo(), phi.hi(), [&](const Index<D>& c) { return std::abs(phi.value(c)) < near; });
      points += cells * static_cast<std::size_t>(particles_per_cell);
      leaves += region_leaves;
    }
    constexpr double kPointBytes = 2 * 3 * sizeof(float) + sizeof(int);  // P, N, region
    total.grids += 1;
    total.points += points;
    total.leaves += leaves;
    total.bytes += kGridBytes + static_cast<double>(points) * kPointBytes +
                   static_cast<double>(leaves) * kLeafBytes;
  }

 private:
  // Voxels of [lo, hi) for which `active` holds, and the 8³ leaf nodes they touch.
  template <typename Active>
  std::pair<std::size_t, std::size_t> count(const Index<D>& lo, const Index<D>& hi,
                                            Active&& active) const {
    std::size_t leaf_count = 1;
    for (int a = 0; a < D; ++a) leaf_count *= static_cast<std::size_t>(leaf_res_[a]);
    std::vector<char> leaf_used(leaf_count, 0);
    std::size_t voxels = 0, leaves = 0;
    forEachCell<D>(lo, hi, [&](const Index<D>& c) {
      if (!active(c)) return;
      ++voxels;
      std::size_t leaf = 0;
      for (int a = D - 1; a >= 0; --a) leaf = leaf * leaf_res_[a] + c[a] / kLeafDim;
      if (!leaf_used[leaf]) {
        leaf_used[leaf] = 1;
        ++leaves;
      }
    });
    return {voxels, leaves};
  }

  static constexpr int kLeafDim = 8;  // openvdb::FloatTree::LeafNodeType::DIM
  // Measured on OpenVDB 10 files: per leaf its value mask twice and a selection mask with
  // per-chunk headers; per grid the name, transform, metadata and the upper tree levels.
  static constexpr double kLeafBytes = 200.0;
  static constexpr double kGridBytes = 10000.0;
  std::array<int, 3> leaf_res_{1, 1, 1};
};

// χ_G as an Int32Grid "region": each cell's region id, active where it is not the ambient's (0,
// the background); "region_names" lists the names in id order.
template <int D>
openvdb::Int32Grid::Ptr regionIdGrid(const InterfaceState<D>& interfaces,
                                     const openvdb::math::Transform::Ptr& transform) {
  openvdb::Int32Grid::Ptr out = openvdb::Int32Grid::create(0);
  out->setName("region");
  out->setTransform(transform);
  out->setGridClass(openvdb::GRID_UNKNOWN);
  auto accessor = out->getAccessor();
  const Grid<D>& grid = interfaces.chi.grid();
  for (std::size_t n = 0; n < grid.cellCount(); ++n)
    if (interfaces.chi[n] != 0)
      accessor.setValue(toCoord<D>(grid.cellFromLinear(n)), interfaces.chi[n]);
  out->insertMeta("region_names", openvdb::StringMetadata(interfaces.table.namesInIdOrder()));
  return out;
}

// Writes `grids` to the hidden temporary file of `path` and reads every grid back (io::File::write
// does not check the stream); returns the temporary's name. On failure it removes it and throws.
std::string writeVerifiedTemporary(const std::string& path, const openvdb::GridPtrVec& grids,
                                   const openvdb::MetaMap& meta) {
  const std::string temporary = temporaryPathFor(path);
  int write_error = 0;
  try {
    openvdb::io::File file(temporary);
    errno = 0;
    file.write(grids, meta);
    write_error = errno;  // io::File::write drops its stream's state; errno outlives it
    file.close();
    // A write cut short leaves sizes OpenVDB would trust on the read-back: walk them first.
    checkVdbStructure(temporary);
    openvdb::io::File check(temporary);
    check.open();
    std::set<std::string> found;
    for (auto it = check.beginName(); it != check.endName(); ++it) found.insert(it.gridName());
    for (const auto& g : grids) {
      if (!found.count(g->getName())) throw IoError("grid \"" + g->getName() + "\" is missing");
      check.readGrid(g->getName());
    }
    check.close();
  } catch (const std::exception& e) {
    const std::string full = diskFullReason(temporary, write_error);  // before the space is freed
    std::remove(temporary.c_str());
    throw IoError(path + ": writing the frame failed: " + (full.empty() ? e.what() : full));
  }
  return temporary;
}

}  // namespace

template <int D>
struct FrameWriter<D>::Impl {
  openvdb::math::Transform::Ptr transform;
};

template <int D>
FrameWriter<D>::FrameWriter(std::string folder, const OutputSpec& spec, const Grid<D>& grid)
    : folder_(std::move(folder)), spec_(spec), grid_(grid), impl_(std::make_unique<Impl>()) {
  openvdb::initialize();
  // Voxel (i,j,k) sits at the centre of cell (i,j,k); 2D layers at z = 0.
  impl_->transform = openvdb::math::Transform::createLinearTransform(grid.dx());
  openvdb::Vec3d offset(0.0, 0.0, 0.0);
  for (int a = 0; a < D; ++a) offset[a] = grid.origin()[a] + 0.5 * grid.dx();
  impl_->transform->postTranslate(offset);
  if (spec.z_up)
    impl_->transform->postRotate(0.5 * openvdb::math::pi<double>(), openvdb::math::X_AXIS);
}

template <int D>
FrameWriter<D>::~FrameWriter() = default;

template <int D>
std::string FrameWriter<D>::fileName(const std::string& prefix, int frame) {
  char number[16];
  std::snprintf(number, sizeof number, "%04d", frame);
  return prefix + "." + number + ".vdb";
}

template <int D>
std::string FrameWriter<D>::pathFor(int frame) const {
  return folder_ + "/" + fileName(spec_.prefix, frame);
}

template <int D>
std::string FrameWriter<D>::particlesPathFor(int frame) const {
  return folder_ + "/" + fileName(spec_.prefix + "_particles", frame);
}

template <int D>
std::string FrameWriter<D>::regionIdsPathFor(int frame) const {
  return folder_ + "/" + fileName(spec_.prefix + "_regions", frame);
}

template <int D>
std::string FrameWriter<D>::filmPathFor(int frame) const {
  return folder_ + "/" + fileName(spec_.prefix + "_film", frame);
}

template <int D>
std::string FrameWriter<D>::write(const InterfaceState<D>& interfaces, const MacField<D>& velocity,
                                  const std::vector<ParticleSet<D>>& particles,
                                  const FrameInfo& info, const FilmParticles<D>* film) const {
  openvdb::GridPtrVec grids;
  const Index<D> all_lo = Index<D>::Zero();
  const Index<D> all_hi = grid_.resolution();
  if (spec_.surface) {
    const Field<float, D> surface = mergedSurface(interfaces);
    grids.push_back(levelSetGrid<D>("surface", grid_, impl_->transform, all_lo, all_hi,
                                    [&](const Index<D>& c) { return surface(c); }));
  }
  if (spec_.regions) {
    for (int id = 0; id < interfaces.table.size(); ++id) {
      if (!interfaces.table[id].active()) continue;  // merged away (its event is in the report)
      const RegionalLevelSet<D>& phi = interfaces.phi[static_cast<std::size_t>(id)];
      auto g = levelSetGrid<D>(interfaces.table[id].name, grid_, impl_->transform, phi.lo(),
                               phi.hi(), [&](const Index<D>& c) { return phi.value(c); });
      g->insertMeta("region_id", openvdb::Int32Metadata(id));
      g->insertMeta("phase", openvdb::StringMetadata(toString(interfaces.table[id].kind)));
      grids.push_back(g);
    }
  }
  if (spec_.velocity) {
    openvdb::Vec3SGrid::Ptr vel = openvdb::Vec3SGrid::create(openvdb::Vec3s(0.0f));
    vel->setName("vel");
    vel->setVectorType(openvdb::VEC_CONTRAVARIANT_RELATIVE);
    vel->setTransform(impl_->transform);
    auto accessor = vel->getAccessor();
    for (std::size_t n = 0; n < grid_.cellCount(); ++n) {
      const Index<D> c = grid_.cellFromLinear(n);
      const Vec<D> u = velocity.cellCentred(c);
      openvdb::Vec3s v(0.0f);
      for (int a = 0; a < D; ++a) v[a] = static_cast<float>(u[a]);
      if (v != openvdb::Vec3s(0.0f)) accessor.setValue(toCoord<D>(c), toFrameAxes(v, spec_.z_up));
    }
    grids.push_back(vel);
  }

  openvdb::MetaMap meta;
  meta.insertMeta("frame", openvdb::Int32Metadata(info.frame));
  meta.insertMeta("time", openvdb::DoubleMetadata(info.time));
  meta.insertMeta("scene_name", openvdb::StringMetadata(info.scene_name));
  meta.insertMeta("scene_hash", openvdb::StringMetadata(info.scene_hash));
  meta.insertMeta("up_axis", openvdb::StringMetadata(spec_.z_up ? "z" : "y"));
  meta.insertMeta("bubblesim_version", openvdb::StringMetadata(bubblesimVersion()));

  // The particles and the region ids go to files of their own: pyopenvdb's readAll (and some
  // importers) refuse a file holding a point grid or an Int32Grid. Every file is written and
  // verified before any is renamed into place, the side files first: a frame file implies its
  // side files, and a frame that fails to write leaves none (only a failed rename of the frame
  // file, after the side files', leaves them).
  std::vector<std::pair<std::string, openvdb::GridPtrVec>> side;  // path, grids
  if (spec_.particles)
    side.push_back(
        {particlesPathFor(info.frame),
         {particlePointGrid<D>(particles, interfaces.table, impl_->transform, spec_.z_up)}});
  if (spec_.region_ids)
    side.push_back({regionIdsPathFor(info.frame), {regionIdGrid<D>(interfaces, impl_->transform)}});
  if (film)
    side.push_back({filmPathFor(info.frame),
                    {filmPointGrid<D>(*film, velocity, impl_->transform, spec_.z_up)}});
  const std::string path = pathFor(info.frame);
  std::vector<std::string> temporaries;  // of side[i], then the frame file's
  const auto removeAll = [&] {
    for (const std::string& t : temporaries) std::remove(t.c_str());
  };
  try {
    for (const auto& [side_path, side_grids] : side)
      temporaries.push_back(writeVerifiedTemporary(side_path, side_grids, meta));
    temporaries.push_back(writeVerifiedTemporary(path, grids, meta));
    for (std::size_t i = 0; i < side.size(); ++i) commitTemporary(temporaries[i], side[i].first);
  } catch (...) {
    removeAll();  // the committed ones are gone from their temporary names already
    throw;
  }
  commitTemporary(temporaries.back(), path);
  return path;
}

template <int D>
FrameSizeEstimate estimateFrameSize(const InterfaceState<D>& interfaces, const OutputSpec& spec,
                                    int particles_per_cell, const Grid<D>& grid) {
  FrameSizeEstimate total;
  GridCount<D> count(grid);
  const float background = static_cast<float>(3.0 * grid.dx());  // as levelSetGrid()
  const Index<D> all_lo = Index<D>::Zero();
  const Index<D> all_hi = grid.resolution();
  if (spec.surface) {
    const Field<float, D> surface = mergedSurface(interfaces);
    count.add(
        all_lo, all_hi, [&](const Index<D>& c) { return std::abs(surface(c)) < background; }, total,
        sizeof(float));
  }
  if (spec.regions) {
    for (const RegionalLevelSet<D>& phi : interfaces.phi)
      count.add(
          phi.lo(), phi.hi(),
          [&](const Index<D>& c) { return std::abs(phi.value(c)) < background; }, total,
          sizeof(float));
  }
  if (spec.velocity)
    count.add(
        all_lo, all_hi, [](const Index<D>&) { return true; }, total, 3 * sizeof(float));
  if (spec.particles) count.addParticles(interfaces, particles_per_cell, grid.dx(), total);
  if (spec.region_ids)
    count.add(
        all_lo, all_hi, [&](const Index<D>& c) { return interfaces.chi(c) != 0; }, total,
        sizeof(std::int32_t));
  return total;
}

template class FrameWriter<2>;
template class FrameWriter<3>;
template FrameSizeEstimate estimateFrameSize<2>(const InterfaceState<2>&, const OutputSpec&, int,
                                                const Grid<2>&);
template FrameSizeEstimate estimateFrameSize<3>(const InterfaceState<3>&, const OutputSpec&, int,
                                                const Grid<3>&);

}  // namespace bubblesim
