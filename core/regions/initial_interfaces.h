// \brief Builds the initial InterfaceState from the scene's shapes: exact regional signed
// distances, χ_G, φ_G and the rest volumes. Rejects scenes whose regions overlap or cover no
// cell of the domain (SceneError naming the region's JSON pointer).
#pragma once

#include "core/regions/interface_state.h"
#include "core/scene/scene.h"

namespace bubblesim {

template <int D>
Grid<D> sceneGrid(const Scene& scene);

// The cells [lo, hi) that a region's level set stores: its shape's bounding box grown by `band`,
// clamped to the grid (the whole grid for unbounded shapes).
template <int D>
void regionCellBox(const Grid<D>& grid, const Shape& shape, double band, Index<D>& lo,
                   Index<D>& hi);

template <int D>
InterfaceState<D> buildInitialInterfaces(const Scene& scene, const Grid<D>& grid);

// The exact initial signed distance of region `id` (as in the RegionTable; 0 is the ambient,
// minus the distance to the nearest other region) at any point x: what buildInitialInterfaces
// samples at the cell centres (without the ±band clamp).
template <int D>
double initialSignedDistance(const Scene& scene, int id, const Vec<D>& x);

}  // namespace bubblesim
