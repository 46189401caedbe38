#include "core/io/vdb_info.h"

#include <sstream>

#include <openvdb/openvdb.h>
#include <openvdb/points/PointCount.h>
#include <openvdb/points/PointDataGrid.h>

#include "core/io/io_error.h"
#include "core/io/isolated_call.h"
#include "core/io/printable_text.h"
#include "core/io/regular_file.h"
#include "core/io/vdb_structure.h"
#include "core/scene/scene_source.h"

namespace bubblesim {
namespace {

// The reader's limits. A frame expands to a few times its size in memory (blosc/zip); the fixed
// part covers the libraries and thread stacks. OpenVDB reads well over 100 MB per CPU second;
// a damaged count (2^31 root tiles) makes it loop on a failed stream for minutes instead.
constexpr std::uint64_t kReaderBaseMemory = std::uint64_t{8} << 30;
constexpr std::uint64_t kReaderMemoryPerFileByte = 64;
constexpr std::uint64_t kReaderBytesPerCpuSecond = std::uint64_t{4} << 20;
// A metadata value or a library message is quoted up to this many characters.
constexpr std::size_t kLongestQuote = 200;

// What the file holds, printable (a control character or an ANSI escape in a grid name or a
// metadata value is shown as \xNN) and cut.
std::string quoted(const std::string& text) {
  if (text.size() <= kLongestQuote) return printableText(text);
  return printableText(text.substr(0, kLongestQuote)) + "... (" + std::to_string(text.size()) +
         " characters)";
}

void printMeta(const openvdb::MetaMap& meta, const std::string& indent, std::ostream& out) {
  for (auto it = meta.beginMeta(); it != meta.endMeta(); ++it) {
    if (it->first.rfind("file_", 0) == 0) continue;  // OpenVDB bookkeeping
    out << indent << quoted(it->first) << " = " << quoted(it->second->str()) << "\n";
  }
}

// OpenVDB's read of the whole file; runs in the isolated reader process.
std::string describeWithOpenVdb(const std::string& path) {
  std::ostringstream out;
  {
    openvdb::io::File file(path);
    file.open();
    out << path << "\n  file metadata:\n";
    printMeta(*file.getMetadata(), "    ", out);
    openvdb::GridPtrVecPtr grids = file.getGrids();
    out << "  grids: " << grids->size() << "\n";
    for (const auto& g : *grids) {
      const openvdb::CoordBBox ibox = g->evalActiveVoxelBoundingBox();
      out << "  - " << quoted(g->getName()) << ": class "
          << openvdb::GridBase::gridClassToString(g->getGridClass()) << ", type " << g->valueType()
          << ", voxel size " << g->voxelSize()[0] << ", active voxels " << g->activeVoxelCount()
          << "\n";
      if (!ibox.empty()) {
        const openvdb::Vec3d wlo = g->indexToWorld(ibox.min()), whi = g->indexToWorld(ibox.max());
        out << "    index bbox " << ibox.min() << " .. " << ibox.max() << ", world bbox " << wlo
            << " .. " << whi << "\n";
      }
      if (g->getGridClass() == openvdb::GRID_LEVEL_SET)
        if (auto f = openvdb::gridPtrCast<openvdb::FloatGrid>(g))
          out << "    background " << f->background() << "\n";
      if (auto points = openvdb::gridPtrCast<openvdb::points::PointDataGrid>(g)) {
        out << "    points " << openvdb::points::pointCount(points->tree()) << ", attributes";
        if (auto leaf = points->tree().cbeginLeaf())
          for (const auto& [name, index] : leaf->attributeSet().descriptor().map())
            out << " " << quoted(name);
        out << "\n";
      }
      printMeta(*g, "    ", out);
    }
    file.close();
  }
  return out.str();
}

}  // namespace

void describeVdbFile(const std::string& path, std::ostream& out) {
  std::uint64_t size = 0;
  switch (fileKind(path, &size)) {
    case FileKind::kMissing:
      throw InputError(path + ": no such file");
    case FileKind::kFolder:
      throw InputError(path + ": is a folder, not a VDB file");
    case FileKind::kOther:
      throw InputError(path + ": " + fileKindProblem(FileKind::kOther) + ", not a VDB file");
    case FileKind::kRegular:
      break;
  }
  checkVdbStructure(path);  // before OpenVDB sizes anything from the file's bytes
  // OpenVDB trusts the sizes inside a grid's data (a damaged one overflows its buffers), so it
  // reads in a process of its own with bounded memory and CPU time.
  openvdb::initialize();  // once, before the fork: the reader process inherits the registry
  IsolationLimits limits;
  limits.memory_bytes = kReaderBaseMemory + kReaderMemoryPerFileByte * size;
  limits.cpu_seconds = 1 + static_cast<unsigned>(size / kReaderBytesPerCpuSecond);
  const IsolatedOutcome read = runIsolated([&path] { return describeWithOpenVdb(path); }, limits);
  const std::string refused = path + ": not a readable OpenVDB file (";
  switch (read.kind) {
    case IsolatedOutcome::Kind::kReturned:
      out << read.text;
      return;
    case IsolatedOutcome::Kind::kThrew:
      throw IoError(refused + quoted(read.text) + ")");
    case IsolatedOutcome::Kind::kOutOfMemory:
      throw IoError(refused + "reading it needs more than " +
                    std::to_string(limits.memory_bytes >> 20) + " MiB: damaged sizes)");
    case IsolatedOutcome::Kind::kTooSlow:
      throw IoError(refused + "reading it took more than " + std::to_string(limits.cpu_seconds) +
                    " s of CPU time: damaged counts)");
    case IsolatedOutcome::Kind::kCrashed:
      throw IoError(refused + "OpenVDB crashed reading its grid data, " + read.text +
                    ": damaged or truncated)");
  }
}

}  // namespace bubblesim
