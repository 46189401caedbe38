#include "apps/bubblesim/thread_limit.h"

#include <string>

#include <omp.h>
#include <tbb/global_control.h>

#include "apps/bubblesim/commands.h"
#include "apps/bubblesim/exit_codes.h"

namespace bubblesim {

ThreadChoice chooseThreads(int requested, const char* slurm_cpus_per_task) {
  if (requested >= 0) return {requested, requested > 0 ? "--threads" : "default"};
  if (slurm_cpus_per_task == nullptr || *slurm_cpus_per_task == '\0') return {0, "default"};
  const std::string text = slurm_cpus_per_task;
  const std::optional<long long> n = parseWholeNumber(text);
  if (!n || *n < 1 || *n > 100000)
    throw CommandError{exit_code::kUsage,
                       "SLURM_CPUS_PER_TASK=" + text +
                           ": expected a positive whole number of threads; fix or unset it, or "
                           "pass --threads N"};
  return {static_cast<int>(*n), "SLURM_CPUS_PER_TASK"};
}

struct ThreadLimit::Impl {
  std::unique_ptr<tbb::global_control> tbb_limit;
};

ThreadLimit::ThreadLimit(int threads) : impl_(std::make_unique<Impl>()) {
  if (threads > 0) {
    omp_set_num_threads(threads);
    impl_->tbb_limit = std::make_unique<tbb::global_control>(
        tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  }
  threads_ = threads > 0 ? threads : omp_get_max_threads();
}

ThreadLimit::~ThreadLimit() = default;

}  // namespace bubblesim
