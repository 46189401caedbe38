// \brief The interface description shared by every stage: the region table, the regional level
// sets φ_i, the indicator χ_G (region index per cell) and the global level set φ_G
// (docs/method.md §2: φ_G < 0 everywhere, minus the distance to the cell's own region boundary,
// clamped to the band r_CP = r_N + 0.5Δx).
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "core/grid/field.h"
#include "core/regions/region_table.h"
#include "core/regions/regional_level_set.h"

namespace bubblesim {

template <int D>
struct InterfaceState {
  RegionTable table;
  std::vector<RegionalLevelSet<D>> phi;  // phi[id], id as in the table
  Field<std::int32_t, D> chi;
  Field<float, D> phi_global;
  float band = 0.0f;  // r_CP in world units

  std::size_t bytes() const;
};

// The cell's share of {φ < 0} by a one-cell linear ramp of the Heaviside: clamp(1/2 − φ/Δx, 0, 1)
// (second order for smooth shapes). The one measure of a region's volume: the report, the
// volume control, the volume correction and the topology stage all use it.
inline double heavisideRamp(float phi, double dx) {
  return std::clamp(0.5 - static_cast<double>(phi) / dx, 0.0, 1.0);
}

// Volume of {φ < 0} by heavisideRamp.
template <int D>
double enclosedVolume(const RegionalLevelSet<D>& phi, const Grid<D>& grid);

// The uniform shift δ of φ_i that brings the region's volume (heavisideRamp) to `rest_volume`
// to first order: (V − V0) / (dV/dφ), dV/dφ counting the cells the ramp crosses; clamped to
// ±Δx/4 a call. Positive: the region is too large (φ_i + δ shrinks it). 0 without a rest
// volume or an interface cell.
template <int D>
double restVolumeShift(const RegionalLevelSet<D>& phi, const Grid<D>& grid, double rest_volume);

// The merged liquid surface (union of liquid regions), or the union of all non-ambient regions
// when the scene has no liquid; clamped to ±band like the regional level sets.
template <int D>
Field<float, D> mergedSurface(const InterfaceState<D>& state);

}  // namespace bubblesim
