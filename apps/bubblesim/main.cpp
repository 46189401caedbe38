// \brief bubblesim: MLSLS bubble and foam simulator (Wang et al., TVCG 2025). Parses the command
// line, runs one subcommand and maps every user-facing error to its exit code (exit_codes.h).
#include <iostream>
#include <new>

#include <CLI/CLI.hpp>

#include "apps/bubblesim/commands.h"
#include "apps/bubblesim/exit_codes.h"
#include "apps/bubblesim/message_text.h"
#include "core/io/frame_writer.h"
#include "core/io/io_error.h"
#include "core/scene/scene_error.h"
#include "core/scene/scene_source.h"
#include "core/sim/simulation.h"

namespace {

constexpr const char* kMaxMemoryHelp =
    "Refuse a scene whose host memory estimate exceeds SIZE (bytes, or K/M/G/T, e.g. 8G)";

int fail(int code, const std::string& message) {
  std::cerr << "bubblesim: error: " << bubblesim::readableMessage(message) << "\n";
  return code;
}

// A path option given as '' would silently mean "not given".
const CLI::Validator kNotEmpty(
    [](std::string& value) { return value.empty() ? std::string("must not be empty") : std::string(); },
    "PATH");

}  // namespace

int main(int argc, char** argv) {
  using namespace bubblesim;
  CLI::App app{"bubblesim: bubble and foam simulation (MLSLS), JSON scene in, OpenVDB frames out"};
  app.set_version_flag("--version", std::string("bubblesim ") + bubblesimVersion());
  app.require_subcommand(1);

  RunOptions run;
  CLI::App* run_cmd = app.add_subcommand("run", "Simulate a scene and write OpenVDB frames");
  run_cmd->add_option("scene", run.scene.path, "Scene JSON file (default: the embedded scene)");
  run_cmd
      ->add_option("--out", run.out, "Output folder (default: scene output.folder, else out/<name>)")
      ->check(kNotEmpty);
  run_cmd->add_option("--frames", run.frames, "Frames to write: A-B or N (simulation starts at 1)");
  run_cmd
      ->add_option("--threads", run.threads,
                   "Threads for OpenMP and TBB (default: SLURM_CPUS_PER_TASK, else all cores)")
      ->check(CLI::NonNegativeNumber);
  run_cmd->add_option("--backend", run.backend, "Volume solver backend")
      ->check(CLI::IsMember({"auto", "cpu", "cuda"}));
  run_cmd->add_option("--set", run.scene.overrides, "Override a scene value: /json/pointer=value")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  run_cmd->add_option("--max-memory", run.max_memory, kMaxMemoryHelp);
  run_cmd
      ->add_option("--vary", run.vary,
                   "Run one variant of this sweep (see `bubblesim sweep`): /json/pointer=v1,v2,...")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  run_cmd->add_option("--task-index", run.task_index,
                      "Which variant of --vary, from 0 (default: SLURM_ARRAY_TASK_ID); output goes "
                      "to <out>/variant_<i>");
  run_cmd
      ->add_option("--checkpoint-every", run.checkpoint_every,
                   "Write <out>/checkpoints/ckpt.<frame>.bin after every N-th frame")
      ->check(CLI::PositiveNumber);
  run_cmd
      ->add_option("--checkpoint-wall", run.checkpoint_wall,
                   "Also checkpoint after the first frame that ends past each MINUTES of wall time")
      ->check(CLI::PositiveNumber);
  run_cmd
      ->add_option("--keep-checkpoints", run.keep_checkpoints,
                   "How many of the newest checkpoints to keep (default 3)")
      ->check(CLI::PositiveNumber);
  run_cmd->add_flag("--resume", run.resume,
                    "Continue from the newest checkpoint in --out that validates");
  run_cmd
      ->add_option("--resume-from", run.resume_from,
                   "Continue from the checkpoint of this frame (implies --resume)")
      ->check(CLI::PositiveNumber);
  run_cmd->add_flag("--force", run.force,
                    "Resume even from a checkpoint written for another scene hash; without "
                    "--resume, replace another scene's run in --out (its frames, report and "
                    "checkpoints)");

  ValidateOptions validate;
  CLI::App* validate_cmd =
      app.add_subcommand("validate", "Parse and check a scene without simulating");
  validate_cmd->add_option("scene", validate.scene.path,
                           "Scene JSON file (default: the embedded scene)");
  validate_cmd
      ->add_option("--set", validate.scene.overrides, "Override a scene value: /json/pointer=value")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  validate_cmd->add_option("--max-memory", validate.max_memory, kMaxMemoryHelp);

  SweepOptions sweep;
  CLI::App* sweep_cmd = app.add_subcommand(
      "sweep", "Expand and check the variants of a parameter sweep (cartesian product of --vary)");
  sweep_cmd->add_option("scene", sweep.scene.path, "Scene JSON file (default: the embedded scene)");
  sweep_cmd
      ->add_option("--vary", sweep.vary,
                   "Values of one scene value: /json/pointer=v1,v2,... (commas inside [] {} \"\" "
                   "do not split); the last --vary varies fastest")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->required();
  sweep_cmd->add_option("--set", sweep.scene.overrides, "Override a scene value in every variant")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  sweep_cmd
      ->add_option("--out", sweep.out,
                   "Write variant_<i>.json and manifest.json here (default: print only)")
      ->check(kNotEmpty);
  sweep_cmd->add_option("--max-memory", sweep.max_memory, kMaxMemoryHelp);

  std::string info_path;
  CLI::App* info_cmd = app.add_subcommand("info", "Describe an OpenVDB frame or a scene file");
  info_cmd->add_option("file", info_path, "FILE.vdb or SCENE.json")->required();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }

  try {
    if (*run_cmd) return runCommand(run);
    if (*validate_cmd) return validateCommand(validate);
    if (*sweep_cmd) return sweepCommand(sweep);
    if (*info_cmd) return infoCommand(info_path);
  } catch (const SceneError& e) {
    return fail(exit_code::kBadScene, e.what());
  } catch (const InputError& e) {
    return fail(exit_code::kNoInput, e.what());
  } catch (const CommandError& e) {
    return fail(e.code, e.message);
  } catch (const OutputError& e) {
    return fail(exit_code::kCannotCreate, e.what());
  } catch (const IoError& e) {
    return fail(exit_code::kIoError, e.what());
  } catch (const NumericalError& e) {
    return fail(exit_code::kInternal, e.what());
  } catch (const std::bad_alloc&) {
    return fail(exit_code::kInternal,
                "out of memory; lower /domain/resolution or run on a larger machine");
  } catch (const std::exception& e) {
    return fail(exit_code::kInternal, std::string("internal error: ") + e.what());
  }
  return exit_code::kInternal;
}
