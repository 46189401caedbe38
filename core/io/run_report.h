// \brief report.json in the output folder: the scene, the machine, one row per frame (time,
// wall seconds, substeps, binding dt limit, seconds per stage, region volumes, topology events,
// memory, file and its bytes)
// and the output size (estimated and actual bytes per frame). Rewritten
// atomically after every frame so a reader always sees a complete document; room for the last
// rewrite is reserved, so that a full disk does not leave it saying "running".
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/io/space_reserve.h"

namespace bubblesim {

struct RegionVolume {
  int id = 0;
  std::string name;
  std::string phase;
  double volume = 0.0;
  std::vector<double> centroid;       // dimension components
  std::vector<double> mean_velocity;  // dimension components
  double perimeter = 0.0;             // 2D only; omitted when 0
  std::string parent;                 // the region it split from; omitted when empty
};

// A topology event (core/regions/topology_event.h) with its regions named.
struct EventRecord {
  std::string kind;  // "split", "merge", "remove"
  double time = 0.0;
  std::string reason;
  std::vector<std::string> regions;  // as TopologyEvent::regions
  std::vector<double> volumes;
};

// Memory at the end of a frame, bytes: the process (resident now and peak so far), the device
// buffers the stages hold, and the two tracker representations (level sets and
// particles), which scale with interface cells and particle count, not regions × domain.
struct FrameMemory {
  std::uint64_t host_resident = 0;
  std::uint64_t host_peak = 0;
  std::uint64_t device = 0;
  std::uint64_t interfaces = 0;  // regional level sets, χ_G and φ_G
  std::uint64_t particles = 0;
};

struct FrameRecord {
  int frame = 0;
  double time = 0.0;
  double wall_s = 0.0;
  int substeps = 0;
  std::string dt_limit;
  std::map<std::string, double> stages;
  std::map<std::string, double> diagnostics;  // e.g. "projection.pressure_iterations"
  std::vector<RegionVolume> regions;          // the regions that exist at the frame's end
  std::vector<EventRecord> events;            // the frame's topology events, in order
  FrameMemory memory;
  std::string file;            // empty when the frame was simulated but not written (--frames)
  std::string particles_file;   // empty unless output.grids.particles
  std::string region_ids_file;  // empty unless output.grids.region_ids
  std::string film_file;        // empty unless /interfacial_flow
  std::uint64_t bytes = 0;      // size of `file` and its side files
};

class RunReport {
 public:
  RunReport(std::string path, nlohmann::json scene, nlohmann::json machine);
  void addFrame(const FrameRecord& record);
  // Resuming: the frame rows of an earlier report.json (its "frames" array) up to `last_frame`;
  // later rows are dropped (those frames are simulated again). Returns how many were kept.
  int restoreFrames(const nlohmann::json& frames, int last_frame);
  // The frame size `validate` estimates (estimateFrameSize), beside the sizes written.
  void setEstimatedFrameBytes(std::uint64_t bytes) { estimated_frame_bytes_ = bytes; }
  nlohmann::json toJson() const;
  // Before the first write: reserves room on the folder's file system for the report's last word
  // (SpaceReserve: the report's size plus a margin). Throws IoError, naming the full disk, when
  // there is not even that much free: a run that could not report its end does not start.
  void reserveRoom();
  // Rewrites report.json (throws IoError) and grows the reserved room with it, as far as the
  // file system allows.
  void write();
  // The run's last word: sets the status, gives up the reserved room and writes, so that a run
  // stopped by a full disk still says so in report.json. Throws IoError.
  void writeFinal(const std::string& status);

 private:
  std::string path_;
  nlohmann::json scene_;
  nlohmann::json machine_;
  nlohmann::json frames_ = nlohmann::json::array();
  std::string status_ = "running";
  std::uint64_t estimated_frame_bytes_ = 0;
  std::unique_ptr<SpaceReserve> reserve_;
};

}  // namespace bubblesim
