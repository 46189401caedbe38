// \brief Host memory of this process as the kernel counts it (Linux /proc and getrusage), for
// the run report's per-frame memory row and the speed/accuracy study (issue #5).
#pragma once

#include <cstdint>

namespace bubblesim {

// Resident set size now, in bytes (/proc/self/statm); 0 where it cannot be read.
std::uint64_t residentBytes();
// Largest resident set size since the process started, in bytes (getrusage ru_maxrss).
std::uint64_t peakResidentBytes();

}  // namespace bubblesim
