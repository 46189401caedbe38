// \brief `--threads N` caps OpenMP and TBB (which OpenVDB uses) together for the process; without
// it, a Slurm job's SLURM_CPUS_PER_TASK sets the count (docs/batch.md).
#pragma once

#include <memory>
#include <string>

namespace bubblesim {

struct ThreadChoice {
  int threads = 0;     // 0: leave the defaults (all cores)
  std::string source;  // "--threads", "SLURM_CPUS_PER_TASK" or "default"
};

// `requested` is --threads (< 0: not given, 0: the machine's default); else SLURM_CPUS_PER_TASK
// when set and non-empty (a positive integer, else CommandError exit 64); else the default.
ThreadChoice chooseThreads(int requested, const char* slurm_cpus_per_task);

class ThreadLimit {
 public:
  explicit ThreadLimit(int threads);  // 0: leave the defaults
  ~ThreadLimit();
  int threads() const { return threads_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int threads_ = 0;
};

}  // namespace bubblesim
