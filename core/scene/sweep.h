// \brief Parameter sweeps (`--vary /pointer=v1,v2,...`, docs/batch.md): the cartesian product of
// the variations in a fixed order (variant 0 first, the last --vary varies fastest) and each
// variant's seed, derived from the scene seed and the variant index so that every variant can be
// run, and reproduced, on its own.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace bubblesim {

struct Variation {
  std::string pointer;                 // "/domain/resolution"
  std::vector<nlohmann::json> values;  // in the order given
  std::vector<std::string> texts;      // each value as the user wrote it
};

// "/pointer=v1,v2,...": the list is split at commas outside [], {} and "...", so
// `/domain/resolution=[64,128],[128,256]` has two values; each is parsed like a --set value (JSON,
// else a string). Throws SceneError naming the argument.
Variation parseVariation(const std::string& argument);

class Sweep {
 public:
  static constexpr std::size_t kMaxVariants = 1000000;

  // Throws SceneError when a pointer is varied twice or the product exceeds kMaxVariants.
  explicit Sweep(std::vector<Variation> variations);

  std::size_t size() const { return size_; }
  const std::vector<Variation>& variations() const { return variations_; }
  bool variesSeed() const;

  // Which value of each variation variant `index` takes (index < size()).
  std::vector<std::size_t> choices(std::size_t index) const;
  // "/a=1 /b=x": the variant's assignments, as the user wrote them.
  std::string describe(std::size_t index) const;
  // The base document with the variant's values set and, unless /seed is varied, its seed
  // replaced by variantSeed(base_seed, index). Throws SceneError naming the pointer.
  nlohmann::json variantDocument(const nlohmann::json& base, std::uint64_t base_seed,
                                 std::size_t index) const;

 private:
  std::vector<Variation> variations_;
  std::size_t size_ = 1;
};

// splitmix64(scene_seed * 2^32 + index) >> 34: a 30-bit seed (a valid /seed), distinct inputs
// for every (seed, index) pair and well mixed, so neighbouring variants are unrelated.
std::uint64_t variantSeed(std::uint64_t scene_seed, std::size_t index);

}  // namespace bubblesim
