// \brief The region table: one row per region Ω_i (docs/method.md §1) with its phase, density and
// rest volume. Row 0 is the ambient region; the rest follow the scene's order.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "core/scene/scene.h"

namespace bubblesim {

struct RegionInfo {
  int id = 0;
  std::string name;
  int phase = 0;  // index into Scene::phases
  PhaseKind kind = PhaseKind::kLiquid;
  double density = 0.0;
  double viscosity = 0.0;
  double rest_volume = 0.0;  // V0 for volume control (Kim et al. 2007), from the initial state
  // Topology (docs/method.md §4 step 4): the region this one split from (-1 for the scene's
  // regions) and the one it merged into (-1 while it exists; a merged region keeps its row, so that
  // ids never change).
  int parent = -1;
  int merged_into = -1;
  bool active() const { return merged_into < 0; }
};

class RegionTable {
 public:
  RegionTable() = default;
  explicit RegionTable(const Scene& scene);

  int size() const { return static_cast<int>(rows_.size()); }
  const RegionInfo& operator[](int id) const { return rows_[static_cast<std::size_t>(id)]; }
  RegionInfo& operator[](int id) { return rows_[static_cast<std::size_t>(id)]; }
  const std::vector<RegionInfo>& rows() const { return rows_; }
  bool hasLiquid() const;
  // Appends a row for a region split from `parent` (same phase, name "<parent>.<n>" with the
  // lowest n no row uses yet); returns its id.
  int addChild(int parent);
  // Appends a row for a bubble of `phase` (index `phase_index`) released by an emitter: name
  // "<emitter>.<n>" with the lowest n no row uses yet, no parent; returns its id.
  int addEmitted(const std::string& emitter, int phase_index, const Phase& phase);
  // The region that `id` is now part of: itself, or where its merges led.
  int survivorOf(int id) const;
  // The row with this name, or -1.
  int find(const std::string& name) const;
  // Every row's name in id order, comma-separated (the frame files' "region_names").
  std::string namesInIdOrder() const;

 private:
  // "<base>.<n>" with the lowest n >= 1 that no row uses, taken. The search starts after the
  // last n taken for `base`: names are never given back, so emitting N bubbles costs O(N) finds,
  // not O(N²).
  std::string takeFreeName(const std::string& base);

  std::vector<RegionInfo> rows_;
  std::map<std::string, int> next_suffix_;  // per base name: where takeFreeName looks first
};

}  // namespace bubblesim
