#include "core/regions/region_table.h"

#include <algorithm>
#include <string>

namespace bubblesim {

RegionTable::RegionTable(const Scene& scene) {
  for (int id = 0; id < scene.regionCount(); ++id) {
    const RegionSpec& spec = scene.region(id);
    const Phase& phase = scene.phases[static_cast<std::size_t>(spec.phase)];
    RegionInfo row;
    row.id = id;
    row.name = spec.name;
    row.phase = spec.phase;
    row.kind = phase.kind;
    row.density = phase.density;
    row.viscosity = phase.viscosity;
    rows_.push_back(row);
  }
}

bool RegionTable::hasLiquid() const {
  return std::any_of(rows_.begin(), rows_.end(),
                     [](const RegionInfo& r) { return r.kind == PhaseKind::kLiquid; });
}

std::string RegionTable::takeFreeName(const std::string& base) {
  int& n = next_suffix_.try_emplace(base, 1).first->second;
  while (find(base + "." + std::to_string(n)) >= 0) ++n;
  return base + "." + std::to_string(n++);
}

int RegionTable::addChild(int parent) {
  RegionInfo row = rows_[static_cast<std::size_t>(parent)];
  row.id = size();
  row.name = takeFreeName(row.name);
  row.parent = parent;
  row.merged_into = -1;
  row.rest_volume = 0.0;
  rows_.push_back(row);
  return row.id;
}

int RegionTable::addEmitted(const std::string& emitter, int phase_index, const Phase& phase) {
  RegionInfo row;
  row.id = size();
  row.name = takeFreeName(emitter);
  row.phase = phase_index;
  row.kind = phase.kind;
  row.density = phase.density;
  row.viscosity = phase.viscosity;
  rows_.push_back(row);
  return row.id;
}

int RegionTable::survivorOf(int id) const {
  while (rows_[static_cast<std::size_t>(id)].merged_into >= 0)
    id = rows_[static_cast<std::size_t>(id)].merged_into;
  return id;
}

std::string RegionTable::namesInIdOrder() const {
  std::string names;
  for (const RegionInfo& r : rows_) names += (names.empty() ? "" : ",") + r.name;
  return names;
}

int RegionTable::find(const std::string& name) const {
  for (const RegionInfo& r : rows_)
    if (r.name == name) return r.id;
  return -1;
}

}  // namespace bubblesim
