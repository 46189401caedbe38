// \brief Random draws that depend only on what they are keyed by (the scene seed, a region, a
// cell, a draw number), never on thread count or history, so runs reproduce exactly for any
// number of threads and after a resume: splitmix64 (Steele, Lea and Flood 2014) and a uniform
// number in [0, 1) from it.
#pragma once

#include <cstdint>

namespace bubblesim {

inline std::uint64_t splitMix64(std::uint64_t x) {
  std::uint64_t z = x + 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// Advances `state` and returns a uniform double in [0, 1) from its top 53 bits.
inline double unitDraw(std::uint64_t& state) {
  state = splitMix64(state);
  return static_cast<double>(state >> 11) * 0x1.0p-53;
}

}  // namespace bubblesim
