// \brief Runs a reader of untrusted bytes in a child process, so that a library that trusts the
// sizes it reads (OpenVDB overflows a heap buffer on a damaged grid; see docs/reliability.md)
// can crash, hang or allocate without taking the caller down: the child's memory and CPU time are
// limited, its stderr is discarded, and what it returns comes back through a pipe.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

namespace bubblesim {

struct IsolationLimits {
  // The child's writable memory (RLIMIT_DATA: heap, anonymous maps, thread stacks); 0: no limit.
  // Not applied under AddressSanitizer, whose shadow memory would count.
  std::uint64_t memory_bytes = 0;
  unsigned cpu_seconds = 0;               // 0: no limit
};

struct IsolatedOutcome {
  enum class Kind {
    kReturned,    // `text` is what the function returned
    kThrew,       // `text` is the exception's message
    kOutOfMemory, // std::bad_alloc: the memory limit was reached
    kTooSlow,     // the CPU-time limit was reached (SIGXCPU)
    kCrashed,     // any other end: `text` names the signal or exit status
  };
  Kind kind = Kind::kCrashed;
  std::string text;
};

// Forks, runs `work` in the child under `limits` and returns how it ended. Throws
// std::runtime_error only when the child cannot be started.
IsolatedOutcome runIsolated(const std::function<std::string()>& work, const IsolationLimits& limits);

}  // namespace bubblesim
