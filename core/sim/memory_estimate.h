// \brief Host memory a scene needs, estimated from the grid and the regions' stored boxes before
// anything is allocated, and the memory the machine has available (/proc/meminfo).
#pragma once

#include <cstddef>
#include <string>

#include "core/scene/scene.h"

namespace bubblesim {

double estimateHostBytes(const Scene& scene);  // bytes
// MemAvailable in bytes, or 0 when it cannot be read.
std::size_t availableHostBytes();
// Throws SceneError at /domain/resolution when the estimate exceeds what is available, or the
// cap `max_bytes` (--max-memory) when that is given (> 0) and smaller.
void requireHostMemory(const Scene& scene, double max_bytes = 0.0);
// "8G", "512M", "1.5GiB", "100000": bytes, with K, M, G, T (optionally followed by "iB" or "B")
// as powers of 1024 like Slurm's --mem; -1 when the text is not such a size.
double parseByteSize(const std::string& text);
// "1.50 GiB", "12.0 MiB", ...
std::string formatBytes(double bytes);

}  // namespace bubblesim
