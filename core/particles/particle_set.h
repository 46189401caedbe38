// \brief The MLSLS particles E_i of one region (docs/method.md §2): points sampling the region's
// boundary from the inside, each with an outward unit normal; structure of arrays.
#pragma once

#include <cstddef>
#include <vector>

#include "core/grid/grid.h"

namespace bubblesim {

// Keeps the values whose flag is true, in order (a per-particle attribute beside a set's keep).
template <typename T>
void keepFlagged(std::vector<T>& values, const std::vector<char>& flags) {
  std::size_t out = 0;
  for (std::size_t n = 0; n < values.size(); ++n)
    if (flags[n]) values[out++] = values[n];
  values.resize(out);
}

template <int D>
struct ParticleSet {
  std::vector<Vec<D>> position;
  std::vector<Vec<D>> normal;  // outward (∇φ_i / |∇φ_i|)

  std::size_t size() const { return position.size(); }
  bool empty() const { return position.empty(); }
  void clear() {
    position.clear();
    normal.clear();
  }
  void add(const Vec<D>& x, const Vec<D>& n) {
    position.push_back(x);
    normal.push_back(n);
  }
  std::size_t bytes() const { return 2 * position.capacity() * sizeof(Vec<D>); }
  // Keeps the particles whose flag is true, in order.
  void keep(const std::vector<char>& flags) {
    keepFlagged(position, flags);
    keepFlagged(normal, flags);
  }
};

}  // namespace bubblesim
