// \brief `bubblesim run`: load and check the scene, then (only then) create the output folder,
// simulate frame by frame and write each frame, the report and the resolved scene atomically.
#include <sys/stat.h>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>

#include "apps/bubblesim/backend.h"
#include "apps/bubblesim/commands.h"
#include "apps/bubblesim/exit_codes.h"
#include "apps/bubblesim/message_text.h"
#include "apps/bubblesim/output_folder.h"
#include "apps/bubblesim/progress.h"
#include "apps/bubblesim/scene_loading.h"
#include "apps/bubblesim/thread_limit.h"
#include "apps/pipeline/stage_factory.h"
#include "core/io/atomic_file.h"
#include "core/io/checkpoint.h"
#include "core/io/frame_writer.h"
#include "core/io/io_error.h"
#include "core/io/machine_info.h"
#include "core/io/process_memory.h"
#include "core/io/regular_file.h"
#include "core/io/run_report.h"
#include "core/regions/region_statistics.h"
#include "core/scene/number_text.h"
#include "core/scene/scene_error.h"
#include "core/sim/memory_estimate.h"
#include "core/sim/simulation.h"
#include "core/sim/state_bytes.h"
#include "core/sim/time_step_limits.h"

namespace bubblesim {
namespace {

std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};

extern "C" void onStopSignal(int sig) {
  g_signal.store(sig);
  g_stop.store(true);
}

void installStopHandlers() {
  struct sigaction action {};
  action.sa_handler = onStopSignal;
  sigemptyset(&action.sa_mask);
  for (int sig : {SIGINT, SIGTERM, SIGUSR1}) sigaction(sig, &action, nullptr);
}

struct FrameRange {
  int first = 1;
  int last = 1;
};

// What a run adds to the scene: where --threads came from and, for one variant of a --vary
// sweep, its index and values (the output goes to <folder>/variant_<i>).
struct RunContext {
  std::string threads_source;
  std::string folder_suffix;
  nlohmann::json variant;  // null unless --vary
  std::string variant_line;
};

std::uint64_t fileBytes(const std::string& path) {
  struct stat info {};
  return stat(path.c_str(), &info) == 0 ? static_cast<std::uint64_t>(info.st_size) : 0;
}

FrameRange parseFrames(const std::string& text, int scene_frames) {
  FrameRange range{1, scene_frames};
  if (text.empty()) return range;
  auto number = [&](const std::string& s) {
    std::size_t used = 0;
    int v = 0;
    try {
      v = std::stoi(s, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != s.size() || s.empty())
      throw CommandError{exit_code::kUsage, "--frames " + text + ": expected A-B or N"};
    return v;
  };
  const auto dash = text.find('-');
  if (dash == std::string::npos) {
    range.first = range.last = number(text);
  } else {
    range.first = number(text.substr(0, dash));
    range.last = number(text.substr(dash + 1));
  }
  if (range.first < 1 || range.last < range.first)
    throw CommandError{exit_code::kUsage, "--frames " + text + ": need 1 <= A <= B"};
  if (range.last > scene_frames)
    throw CommandError{exit_code::kUsage,
                       "--frames " + text + ": the scene has " + std::to_string(scene_frames) +
                           " frames; add --set /time/frames=" + std::to_string(range.last)};
  return range;
}

void warn(const std::string& text) {
  std::cerr << "bubblesim: warning: " << readableMessage(text) << "\n";
}

// Where a resumed run continues: after `frame` (0: from the start), from checkpoint `path`.
struct ResumePoint {
  int frame = 0;
  std::string path;
};

// --resume / --resume-from: restores the newest checkpoint in <folder>/checkpoints that validates
// (a damaged one is reported and skipped) and the report's rows up to its frame, into memory
// only: it writes nothing, so a refused resume leaves the folder as it was.
template <int D>
ResumePoint resumeRun(Simulation<D>& sim, const Scene& scene, const RunOptions& options,
                      const std::string& folder, const FrameRange& range, RunReport& report) {
  auto found = listCheckpoints(folder);
  if (options.resume_from > 0) {
    std::vector<std::pair<int, std::string>> picked;
    for (const auto& entry : found)
      if (entry.first == options.resume_from) picked.push_back(entry);
    if (picked.empty())
      throw CommandError{exit_code::kNoInput, "--resume-from " +
                                                  std::to_string(options.resume_from) + ": no " +
                                                  checkpointPath(folder, options.resume_from)};
    found = picked;
  }
  for (const auto& [frame, path] : found) {
    Checkpoint checkpoint;
    try {
      checkpoint = readCheckpoint(path);
    } catch (const CheckpointError& e) {
      warn(path + ": " + e.what() + "; skipped");
      continue;
    }
    if (checkpoint.frame != frame) {
      warn(path + ": holds frame " + std::to_string(checkpoint.frame) + "; skipped");
      continue;
    }
    if (frame > range.last) {
      warn(path + ": frame " + std::to_string(frame) + " is past the last frame " +
           std::to_string(range.last) + "; skipped");
      continue;
    }
    if (checkpoint.scene_hash != scene.hash) {
      if (!options.force)
        throw CommandError{exit_code::kBadScene,
                           path + ": written for scene hash " + checkpoint.scene_hash +
                               ", but this scene's hash is " + scene.hash +
                               " (the scene changed); refusing to resume (--force resumes "
                               "anyway)"};
      warn(path + ": written for scene hash " + checkpoint.scene_hash + ", this scene is " +
           scene.hash + "; resuming anyway (--force)");
    }
    try {
      sim.loadState(checkpoint.payload);
    } catch (const StateFormatError& e) {
      throw CommandError{exit_code::kBadScene, path + ": does not fit this scene (" + e.what() +
                                                   "); start afresh without --resume"};
    }
    const nlohmann::json previous = readFolderJson(folder + "/report.json");
    if (previous.is_null() && fileKind(folder + "/report.json") != FileKind::kMissing)
      warn(folder + "/report.json cannot be read as JSON; its frame rows are lost");
    const int kept = previous.is_object() && previous.contains("frames")
                         ? report.restoreFrames(previous.at("frames"), frame)
                         : report.restoreFrames(nlohmann::json::array(), frame);
    if (kept != frame)
      warn(folder + "/report.json holds " + std::to_string(kept) + " of the " +
           std::to_string(frame) + " frame rows before the checkpoint");
    return {frame, path};
  }
  if (options.resume_from > 0)
    throw CommandError{exit_code::kNoInput, "--resume-from " + std::to_string(options.resume_from) +
                                                ": " + checkpointPath(folder, options.resume_from) +
                                                " cannot be used"};
  warn("--resume: no usable checkpoint in " + checkpointFolder(folder) +
       "/; starting from frame 1");
  return {};
}

// --out, else the scene's output.folder, else out/<scene name>; a --vary variant's subfolder.
std::string outputFolder(const Scene& scene, const RunOptions& options, const RunContext& context) {
  const std::string folder = !options.out.empty()           ? options.out
                             : !scene.output.folder.empty() ? scene.output.folder
                                                            : "out/" + scene.name;
  return folder + context.folder_suffix;
}

// Creates the output folder and takes its lock; with `clear` (--force over another scene's run)
// removes that run's files; removes the temporaries of killed runs; writes the resolved scene.
// A signal before that stops the run with nothing written.
std::unique_ptr<FolderLock> claimOutputFolder(const std::string& folder, const Scene& scene,
                                              bool clear) {
  if (g_stop.load())
    throw CommandError{exit_code::kStopped, "stopped by signal " + std::to_string(g_signal.load()) +
                                                " before the first frame; nothing was written"};
  ensureWritableFolder(folder);
  requireCheckpointPlaces(folder);
  auto lock = std::make_unique<FolderLock>(folder);
  if (clear)
    warn(folder + ": --force: removed " + std::to_string(clearOtherScene(folder, scene.hash)) +
         " files of another scene's run");
  if (const int stale = removeStaleTemporaries(folder); stale > 0)
    warn(folder + ": removed " + std::to_string(stale) + " temporary files of an interrupted run");
  writeFileAtomically(folder + "/scene.resolved.json", scene.resolved.dump(2) + "\n");
  return lock;
}

RunReport startReport(const std::string& folder, const Scene& scene, const RunOptions& options,
                      const RunContext& context, const Backend& backend, const ThreadLimit& threads,
                      const FrameSizeEstimate& frame_size) {
  nlohmann::json machine = describeHost();
  machine["threads"] = threads.threads();
  machine["threads_source"] = context.threads_source;
  machine["backend"] = backend.name;
  machine["device"] = backend.device;
  machine["bubblesim_version"] = bubblesimVersion();
  nlohmann::json scene_info = {
      {"name", scene.name},
      {"hash", scene.hash},
      {"source", options.scene.path.empty() ? "<default>" : options.scene.path},
      {"resolved", "scene.resolved.json"},
      {"dimension", scene.dimension}};
  if (!context.variant.is_null()) scene_info["variant"] = context.variant;
  RunReport report(folder + "/report.json", scene_info, machine);
  report.setEstimatedFrameBytes(static_cast<std::uint64_t>(std::llround(frame_size.bytes)));
  return report;
}

// The run's opening lines: scene, backend, threads, stages, frames and folder.
template <int D>
void announceRun(Progress& progress, const Scene& scene, const Simulation<D>& sim,
                 const RunContext& context, const Backend& backend, const ThreadLimit& threads,
                 const FrameRange& range, const std::string& folder) {
  progress.message(
      "bubblesim " + std::string(bubblesimVersion()) + ": scene \"" + scene.name + "\" (" +
      std::to_string(scene.dimension) + "D, " + std::to_string(sim.state().grid.cellCount()) +
      " cells, " + std::to_string(sim.state().interfaces.table.size()) + " regions), backend " +
      backend.name + (backend.note.empty() ? "" : " (" + backend.note + ")") + ", " +
      std::to_string(threads.threads()) + " threads" +
      (context.threads_source == "SLURM_CPUS_PER_TASK" ? " (SLURM_CPUS_PER_TASK)" : ""));
  if (!context.variant_line.empty()) progress.message(context.variant_line);
  std::string stages;
  for (const std::string& s : sim.stageNames()) stages += " " + s;
  progress.message("stages:" + (stages.empty() ? std::string(" none (nothing moves)") : stages));
  progress.message("writing frames " + std::to_string(range.first) + "-" +
                   std::to_string(range.last) + " to " + folder + "/");
}

// --checkpoint-every / --checkpoint-wall: the state at the last completed frame, kept in memory,
// written when due; a signal in the middle of a frame checkpoints it (the frame's partial
// substeps are dropped and simulated again on resume).
class Checkpoints {
 public:
  Checkpoints(const std::string& folder, const Scene& scene, const RunOptions& options,
              Progress& progress, int start_frame)
      : folder_(folder),
        scene_(scene),
        options_(options),
        progress_(progress),
        state_frame_(start_frame),
        start_(std::chrono::steady_clock::now()) {}

  // Frame f is complete with `state`; writes it when due, unless the run is stopping (then
  // stopped() does).
  void frameDone(int f, std::vector<char> state, bool stopping) {
    state_ = std::move(state);
    state_frame_ = f;
    const double minutes =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count() / 60;
    bool due = options_.checkpoint_every > 0 && f % options_.checkpoint_every == 0;
    if (options_.checkpoint_wall > 0 &&
        minutes >= (wall_checkpoints_ + 1) * options_.checkpoint_wall) {
      wall_checkpoints_ = static_cast<int>(minutes / options_.checkpoint_wall);
      due = true;
    }
    if (due && !stopping) write(f);
  }

  // Stopped after `frame`: writes its state unless none was kept this run (before this run's
  // first frame ends; a resumed run's checkpoint is already on disk).
  void stopped(int frame) {
    if (!state_.empty() && state_frame_ == frame) write(frame);
  }

 private:
  void write(int frame) {
    const std::string path = checkpointPath(folder_, frame);
    ensureWritableFolder(checkpointFolder(folder_));
    writeCheckpoint(path, {frame, scene_.hash, state_});
    pruneCheckpoints(folder_, options_.keep_checkpoints);
    progress_.message("checkpoint " + path);
  }

  const std::string& folder_;
  const Scene& scene_;
  const RunOptions& options_;
  Progress& progress_;
  std::vector<char> state_;
  int state_frame_;
  std::chrono::steady_clock::time_point start_;
  int wall_checkpoints_ = 0;
};

// report.json's last word on a run that failed; when even that cannot be written (the reserved
// room did not suffice), stderr says so and the run's own error follows.
void recordFailure(RunReport& report, const std::string& status) {
  try {
    report.writeFinal(status);
  } catch (const IoError& e) {
    warn(std::string(e.what()) + "; report.json does not record the failure");
  }
}

int stopRun(int frame, const std::string& folder, Checkpoints& checkpoints, RunReport& report) {
  checkpoints.stopped(frame);
  report.writeFinal("stopped by signal " + std::to_string(g_signal.load()) + " after frame " +
                    std::to_string(frame));
  std::cerr << "bubblesim: stopped by signal " << g_signal.load() << "; frames up to " << frame
            << " are complete in " << folder << "/\n";
  return exit_code::kStopped;
}

// The frame's figures from the simulation: time, substeps, stage timings and diagnostics.
FrameRecord frameRecord(const FrameStats& stats) {
  FrameRecord record;
  record.frame = stats.frame;
  record.time = stats.time;
  record.substeps = stats.substeps;
  record.dt_limit = stats.dt_limit;
  record.stages = stats.stage_seconds;
  record.diagnostics = stats.diagnostics;
  return record;
}

// Writes the frame's VDB files (and particles, region ids) and records their names and sizes.
template <int D>
void writeFrameFiles(const FrameWriter<D>& writer, const SimState<D>& state,
                     const FrameStats& stats, const Scene& scene, FrameRecord& record) {
  const FrameInfo info{stats.frame, stats.time, scene.name, scene.hash};
  record.file = writer.write(state.interfaces, state.velocity, state.particles, info,
                             scene.interfacial_flow ? &state.film : nullptr);
  record.bytes = fileBytes(record.file);
  if (scene.interfacial_flow) {
    record.film_file = writer.filmPathFor(stats.frame);
    record.bytes += fileBytes(record.film_file);
  }
  if (scene.output.particles) {
    record.particles_file = writer.particlesPathFor(stats.frame);
    record.bytes += fileBytes(record.particles_file);
  }
  if (scene.output.region_ids) {
    record.region_ids_file = writer.regionIdsPathFor(stats.frame);
    record.bytes += fileBytes(record.region_ids_file);
  }
}

// Volume, centroid, mean velocity and perimeter of every region.
template <int D>
void recordRegions(const SimState<D>& state, FrameRecord& record) {
  const InterfaceState<D>& interfaces = state.interfaces;
  const auto statistics = regionStatistics(interfaces, state.velocity);
  for (const RegionInfo& r : interfaces.table.rows()) {
    if (!r.active()) continue;  // merged away: its event says so
    const RegionStatistics<D>& st = statistics[static_cast<std::size_t>(r.id)];
    RegionVolume row{r.id, r.name, toString(r.kind), st.volume, {}, {}, st.perimeter, {}};
    if (r.parent >= 0) row.parent = interfaces.table[r.parent].name;
    for (int a = 0; a < D; ++a) {
      row.centroid.push_back(st.centroid[a]);
      row.mean_velocity.push_back(st.mean_velocity[a]);
    }
    record.regions.push_back(std::move(row));
  }
}

// The frame's topology events, their regions named.
void recordEvents(const FrameStats& stats, const RegionTable& table, FrameRecord& record) {
  for (const TopologyEvent& e : stats.events) {
    EventRecord row{toString(e.kind), e.time, e.reason, {}, e.volumes};
    for (int id : e.regions) row.regions.push_back(table[id].name);
    record.events.push_back(std::move(row));
  }
}

// "frame 12: bubble split into bubble, bubble.1 (pinched off)", for the progress output.
std::string eventLine(int frame, const EventRecord& e) {
  std::string line = "frame " + std::to_string(frame) + ": ";
  auto list = [&](std::size_t from) {
    std::string names;
    for (std::size_t k = from; k < e.regions.size(); ++k)
      names += (k > from ? ", " : "") + e.regions[k];
    return names;
  };
  if (e.kind == "split")
    line += e.regions[0] + " split into " + list(0);
  else if (e.kind == "merge")
    line += e.regions[1] + " merged into " + e.regions[0];

  else
    line += e.regions[0] + " lost a fragment of " + numberText(e.volumes[0]) + " (volume)";
  return line + " (" + e.reason + ")";
}

// One line per event, but one for all the bubbles the frame emitted, the first three and the
// last named: "frame 12: emitted nozzle.4, nozzle.5 (2 bubbles)",
// "frame 1: emitted b.1, b.2, b.3, ..., b.1089 (1089 bubbles)".
std::vector<std::string> eventLines(int frame, const std::vector<EventRecord>& events) {
  std::vector<std::string> lines, emitted;
  for (const EventRecord& e : events) {
    if (e.kind == "emit")
      emitted.push_back(e.regions[0]);
    else
      lines.push_back(eventLine(frame, e));
  }
  if (emitted.empty()) return lines;
  std::string names;
  for (std::size_t k = 0; k < emitted.size(); ++k) {
    if (k == 3 && emitted.size() > 4) {
      names += ", ..., " + emitted.back();
      break;
    }
    names += (k > 0 ? ", " : "") + emitted[k];
  }
  lines.push_back("frame " + std::to_string(frame) + ": emitted " + names + " (" +
                  std::to_string(emitted.size()) +
                  (emitted.size() == 1 ? " bubble)" : " bubbles)"));
  return lines;
}

template <int D>
void recordMemory(const Pipeline<D>& pipeline, Device device, FrameRecord& record) {
  const SimState<D>& state = pipeline.simulation.state();
  record.memory.host_resident = residentBytes();
  record.memory.host_peak = peakResidentBytes();
  record.memory.device = deviceBytesHeld(pipeline.resources, device);
  record.memory.interfaces = state.interfaces.bytes();
  for (const ParticleSet<D>& set : state.particles) record.memory.particles += set.bytes();
}

Device stageDevice(const Backend& backend) {
  return backend.name == "cuda" ? Device::kCuda : Device::kCpu;
}

template <int D>
int simulate(const Scene& scene, const RunOptions& options, const RunContext& context,
             const FrameRange& range, const Backend& backend, const ThreadLimit& threads) {
  const Device device = stageDevice(backend);
  Pipeline<D> pipeline(scene, device);  // the initial state holds the last scene check (overlaps)
  Simulation<D>& sim = pipeline.simulation;
  const Grid<D>& grid = sim.state().grid;
  const FrameSizeEstimate frame_size = estimateFrameSize(sim.state().interfaces, scene.output,
                                                         scene.method.particles_per_cell, grid);

  // Nothing is created on disk before the scene, the checkpoint to resume from and the folder's
  // owner have passed every check.
  const std::string folder = outputFolder(scene, options, context);
  RunReport report = startReport(folder, scene, options, context, backend, threads, frame_size);
  const bool resume = options.resume || options.resume_from > 0;
  const ResumePoint resumed =
      resume ? resumeRun(sim, scene, options, folder, range, report) : ResumePoint{};
  const FolderOwner owner = folderOwner(folder, scene);
  const bool fresh = resumed.frame == 0;  // a resumed run's checkpoint already vouched for it
  if (fresh) requireOwnFolder(folder, owner, options.force);
  const auto lock = claimOutputFolder(folder, scene, fresh && owner.present && !owner.same_scene);
  const FrameWriter<D> writer(folder, scene.output, grid);
  Progress progress(range.first, range.last);
  announceRun(progress, scene, sim, context, backend, threads, range, folder);
  if (!fresh)
    progress.message("resuming after frame " + std::to_string(resumed.frame) + " from " +
                     resumed.path);
  const int start_frame = resumed.frame;
  Checkpoints checkpoints(folder, scene, options, progress, start_frame);
  // report.json says "running" from the start, with room for its last word reserved first.
  report.reserveRoom();
  report.write();

  // One frame: advance, write its files, report and checkpoint it.
  enum class FrameEnd { kDone, kInterrupted, kStopping };
  const auto run_frame = [&](int f) {
    const auto t0 = std::chrono::steady_clock::now();
    const FrameStats stats = sim.advanceFrame(&g_stop);
    if (stats.interrupted) return FrameEnd::kInterrupted;
    FrameRecord record = frameRecord(stats);
    if (f >= range.first) writeFrameFiles(writer, sim.state(), stats, scene, record);
    recordRegions(sim.state(), record);
    recordEvents(stats, sim.state().interfaces.table, record);
    recordMemory(pipeline, device, record);
    record.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    report.addFrame(record);
    report.write();
    for (const std::string& line : eventLines(stats.frame, record.events)) progress.message(line);
    progress.frameDone(stats.frame, stats.time, stats.substeps, record.wall_s, record.file);
    const bool stopping = g_stop.load() && f < range.last;
    checkpoints.frameDone(f, sim.saveState(), stopping);
    return stopping ? FrameEnd::kStopping : FrameEnd::kDone;
  };
  for (int f = start_frame + 1; f <= range.last; ++f) {
    FrameEnd end = FrameEnd::kDone;
    try {
      end = run_frame(f);
    } catch (const std::exception& e) {  // a blow-up, a CFL violation, a write that failed, ...
      recordFailure(report, "failed in frame " + std::to_string(f) + ": " + e.what());
      throw;
    }
    if (end == FrameEnd::kInterrupted) return stopRun(f - 1, folder, checkpoints, report);
    if (end == FrameEnd::kStopping) return stopRun(f, folder, checkpoints, report);
  }
  report.writeFinal("complete");
  progress.message("done: " + std::to_string(range.last - range.first + 1) + " frame(s) in " +
                   folder + "/ (report.json, scene.resolved.json)");
  return exit_code::kOk;
}

int runScene(const Scene& scene, const RunOptions& options, const RunContext& context,
             const ThreadLimit& threads) {
  requireFeasibleSubsteps(scene);
  const FrameRange range = parseFrames(options.frames, scene.time.frames);
  const Backend backend = resolveBackend(options.backend);
  requireHostMemory(scene, maxMemoryBytes(options.max_memory));
  return scene.dimension == 2 ? simulate<2>(scene, options, context, range, backend, threads)
                              : simulate<3>(scene, options, context, range, backend, threads);
}

}  // namespace

int runCommand(const RunOptions& options) {
  installStopHandlers();  // first: a signal during set-up must stop cleanly too
  const ThreadChoice choice = chooseThreads(options.threads, std::getenv("SLURM_CPUS_PER_TASK"));
  const ThreadLimit threads(choice.threads);
  maxMemoryBytes(options.max_memory);  // a bad size is reported before the scene is read
  RunContext context;
  context.threads_source = choice.source;
  if (options.vary.empty()) {
    if (!options.task_index.empty())
      throw CommandError{exit_code::kUsage, "--task-index " + options.task_index +
                                                ": needs --vary (the sweep to pick a variant of)"};
    return runScene(loadScene(options.scene), options, context, threads);
  }
  const SweepPlan plan = loadSweep(options.scene, options.vary);
  const std::size_t index =
      chooseTaskIndex(options.task_index, std::getenv("SLURM_ARRAY_TASK_ID"), plan.sweep.size());
  try {
    const Scene scene = variantScene(plan, index);
    context.folder_suffix = "/variant_" + std::to_string(index);
    context.variant = {{"index", index},
                       {"count", plan.sweep.size()},
                       {"values", variantValues(plan, index)},
                       {"seed", scene.seed},
                       {"base_hash", plan.base.hash}};
    context.variant_line = "variant " + std::to_string(index) + " of " +
                           std::to_string(plan.sweep.size()) + ": " + plan.sweep.describe(index) +
                           " (seed " + std::to_string(scene.seed) + ")";
    return runScene(scene, options, context, threads);
  } catch (const SceneError& e) {
    throw SceneError(variantLabel(plan, index), e.what());
  }
}

}  // namespace bubblesim
