// \brief The per-region loop of the trackers' stages. A foam has many small regions: run one
// after another, each with its own parallel loops, they would cost a fork and join per loop per
// region and leave their serial parts (band walks, flood fills, sweeps) to one thread. So the
// regions whose work (particles, or the level set's cells with levelset) is under both
// kSmallRegionWork and half a thread's share run side by side, one region per task, their own
// loops serial inside it (nested parallel regions run on one thread); the larger ones (the
// ambient, a bath) one after another with their loops parallel. A region's work reads shared
// data and writes its own only, so the results do not depend on the split or the thread count.
#pragma once

#include <omp.h>

#include <algorithm>
#include <cstddef>
#include <vector>

namespace bubblesim::cpu {

constexpr std::size_t kSmallRegionWork = 16384;

// Calls work(id) once for every id < regions; size(id) is region id's work.
template <class Size, class Work>
void forEachRegion(std::size_t regions, Size&& size, Work&& work) {
  std::vector<std::size_t> sizes(regions);
  std::size_t total = 0;
  for (std::size_t id = 0; id < regions; ++id) total += sizes[id] = size(id);
  const std::size_t share = total / (2 * static_cast<std::size_t>(omp_get_max_threads()));
  std::vector<std::size_t> small;
  for (std::size_t id = 0; id < regions; ++id) {
    if (sizes[id] < std::max(kSmallRegionWork, share))
      small.push_back(id);
    else
      work(id);
  }
  const std::ptrdiff_t count = static_cast<std::ptrdiff_t>(small.size());
#pragma omp parallel for schedule(dynamic, 1) if (count > 1)
  for (std::ptrdiff_t k = 0; k < count; ++k) work(small[static_cast<std::size_t>(k)]);
}

}  // namespace bubblesim::cpu
