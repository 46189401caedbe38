#include "core/io/run_report.h"

#include <cerrno>

#include "core/io/atomic_file.h"
#include "core/io/disk_space.h"
#include "core/io/io_error.h"

namespace bubblesim {

RunReport::RunReport(std::string path, nlohmann::json scene, nlohmann::json machine)
    : path_(std::move(path)), scene_(std::move(scene)), machine_(std::move(machine)) {}

void RunReport::addFrame(const FrameRecord& r) {
  nlohmann::json row;
  row["frame"] = r.frame;
  row["time"] = r.time;
  row["wall_s"] = r.wall_s;
  row["substeps"] = r.substeps;
  row["dt_limit"] = r.dt_limit;
  row["stages"] = nlohmann::json::object();
  for (const auto& [name, seconds] : r.stages) row["stages"][name] = seconds;
  row["diagnostics"] = nlohmann::json::object();
  for (const auto& [name, value] : r.diagnostics) row["diagnostics"][name] = value;
  row["regions"] = nlohmann::json::array();
  for (const auto& v : r.regions) {
    nlohmann::json region = {
        {"id", v.id}, {"name", v.name}, {"phase", v.phase}, {"volume", v.volume}};
    if (!v.centroid.empty()) region["centroid"] = v.centroid;
    if (!v.mean_velocity.empty()) region["mean_velocity"] = v.mean_velocity;
    if (v.perimeter > 0) region["perimeter"] = v.perimeter;
    if (!v.parent.empty()) region["parent"] = v.parent;
    row["regions"].push_back(std::move(region));
  }
  row["events"] = nlohmann::json::array();
  for (const EventRecord& e : r.events)
    row["events"].push_back({{"kind", e.kind},
                             {"time", e.time},
                             {"reason", e.reason},
                             {"regions", e.regions},
                             {"volumes", e.volumes}});
  row["memory"] = {{"host_resident_bytes", r.memory.host_resident},
                   {"host_peak_bytes", r.memory.host_peak},
                   {"device_bytes", r.memory.device},
                   {"interface_bytes", r.memory.interfaces},
                   {"particle_bytes", r.memory.particles}};
  row["file"] = r.file.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.file);
  if (!r.particles_file.empty()) row["particles_file"] = r.particles_file;
  if (!r.region_ids_file.empty()) row["region_ids_file"] = r.region_ids_file;
  if (!r.film_file.empty()) row["film_file"] = r.film_file;
  row["bytes"] = r.file.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.bytes);
  frames_.push_back(std::move(row));
}

int RunReport::restoreFrames(const nlohmann::json& frames, int last_frame) {
  frames_ = nlohmann::json::array();
  if (!frames.is_array()) return 0;
  for (const nlohmann::json& row : frames)
    if (row.is_object() && row.contains("frame") && row.at("frame").is_number_integer() &&
        row.at("frame").get<int>() <= last_frame)
      frames_.push_back(row);
  return static_cast<int>(frames_.size());
}

nlohmann::json RunReport::toJson() const {
  std::uint64_t written = 0;
  std::uint64_t files = 0;
  for (const nlohmann::json& row : frames_)
    if (row.at("bytes").is_number()) {
      written += row.at("bytes").get<std::uint64_t>();
      ++files;
    }
  const nlohmann::json output = {
      {"estimated_bytes_per_frame", estimated_frame_bytes_},
      {"files", files},
      {"bytes_written", written},
      {"bytes_per_frame",
       files > 0 ? nlohmann::json((written + files / 2) / files) : nlohmann::json(nullptr)}};
  return {{"status", status_},
          {"scene", scene_},
          {"machine", machine_},
          {"frames", frames_},
          {"output", output}};
}

namespace {

// More than a frame row and a failure message add to the report.
constexpr std::uint64_t kReportGrowthMargin = 64 * 1024;

}  // namespace

void RunReport::reserveRoom() {
  reserve_ = std::make_unique<SpaceReserve>(parentFolder(path_));
  if (!reserve_->ensure(toJson().dump(2).size() + kReportGrowthMargin)) {
    reserve_->release();
    throw IoError(path_ + ": cannot start the run: " + diskFullReason(path_, ENOSPC));
  }
}

void RunReport::write() {
  const std::string text = toJson().dump(2) + "\n";
  writeFileAtomically(path_, text);
  if (reserve_) reserve_->ensure(text.size() + kReportGrowthMargin);
}

void RunReport::writeFinal(const std::string& status) {
  status_ = status;
  if (reserve_) reserve_->release();
  writeFileAtomically(path_, toJson().dump(2) + "\n");
}

}  // namespace bubblesim
