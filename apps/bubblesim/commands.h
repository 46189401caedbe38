// \brief The subcommands of `bubblesim`: run, validate, sweep, info. Each returns an exit code or
// throws one of the user-facing errors that main() maps to exit codes.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace bubblesim {

struct SceneInput {
  std::string path;                    // empty: the embedded default scene
  std::vector<std::string> overrides;  // --set /pointer=value
};

struct RunOptions {
  SceneInput scene;
  std::string out;     // --out; empty: the scene's output.folder, else out/<scene name>
  std::string frames;  // --frames A-B or N; empty: all
  int threads = -1;    // --threads; -1: not given (SLURM_CPUS_PER_TASK, else all cores)
  std::string backend = "auto";
  std::string max_memory;         // --max-memory SIZE; empty: no cap
  std::vector<std::string> vary;  // --vary /pointer=v1,v2,...: run one variant
  std::string task_index;         // --task-index I; empty: SLURM_ARRAY_TASK_ID
  int checkpoint_every = 0;       // --checkpoint-every N frames; 0: off
  double checkpoint_wall = 0.0;   // --checkpoint-wall MINUTES; 0: off
  int keep_checkpoints = 3;       // --keep-checkpoints K
  bool resume = false;            // --resume
  int resume_from = 0;            // --resume-from FRAME; 0: the newest that validates
  bool force = false;             // --force: resume despite another scene hash
};

struct ValidateOptions {
  SceneInput scene;
  std::string max_memory;
};

struct SweepOptions {
  SceneInput scene;
  std::vector<std::string> vary;
  std::string out;  // empty: print the table only
  std::string max_memory;
};

// "42" -> 42: digits only (no sign, no spaces), at most 18 of them; nullopt otherwise. For
// indices and counts from options and environment variables.
inline std::optional<long long> parseWholeNumber(const std::string& text) {
  if (text.empty() || text.size() > 18) return std::nullopt;
  long long n = 0;
  for (char c : text) {
    if (c < '0' || c > '9') return std::nullopt;
    n = n * 10 + (c - '0');
  }
  return n;
}

// A user error that is not a scene error: carries its exit code.
struct CommandError {
  int code;
  std::string message;
};

int runCommand(const RunOptions& options);
int validateCommand(const ValidateOptions& options);
int sweepCommand(const SweepOptions& options);
int infoCommand(const std::string& path);

}  // namespace bubblesim
