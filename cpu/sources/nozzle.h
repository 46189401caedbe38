// \brief The geometry of a liquid source (/sources, docs/method.md "Sources: liquid sources"):
// the nozzle, the cells within the disk's radius of its axis (a segment's half-width in 2D) and
// less than kNozzleDepthCells cells from its side, and the patch, the side's faces of those cells.
// The projection treats the nozzle as a body the liquid moves through at the inflow speed: every
// face of a nozzle cell has its velocity prescribed (the inflow along the axis, 0 across it), so
// the liquid leaves through the nozzle's far end only, whatever the densities around it. The
// stage keeps the nozzle full of the liquid.
#pragma once

#include "core/grid/grid.h"
#include "core/scene/scene.h"

namespace bubblesim::cpu {

template <int D>
struct Nozzle {
  int axis = 1, side = 1;
  Vec<D> centre = Vec<D>::Zero();  // on the wall
  double radius = 0.0;             // the disk's, as given: which cells are the nozzle's
  double wall_radius = 0.0;        // the cylinder's: that of a disk of the patch's area
  double depth = 0.0;
  double speed = 0.0;

  // +1 where the domain lies towards +axis from the wall (a low side), −1 on a high side.
  double inward() const { return side == 0 ? 1.0 : -1.0; }
  // How far x lies from the wall into the domain.
  double height(const Vec<D>& x) const { return inward() * (x[axis] - centre[axis]); }
  // How far x lies from the nozzle's axis.
  double radial(const Vec<D>& x) const {
    Vec<D> r = x - centre;
    r[axis] = 0.0;
    return r.norm();
  }
  // Whether the cell centred at x is one of the nozzle's.
  bool holdsCell(const Vec<D>& x) const { return radial(x) <= radius && height(x) < depth; }
  // Signed distance to the cylinder of `wall_radius` and `depth` behind the wall, which extends
  // past the wall (so the wall is no surface of it): negative inside.
  double distance(const Vec<D>& x) const;
  // The patch's area, Σ over its faces of the face area (m in 2D).
  double patchArea(const Grid<D>& grid) const;
  // The inflow per second, speed · patch area.
  double rate(const Grid<D>& grid) const { return speed * patchArea(grid); }
  // The cells [lo, hi) (hi exclusive) of the nozzle's box grown by `margin`, clamped to the grid.
  void cellBox(const Grid<D>& grid, double margin, Index<D>& lo, Index<D>& hi) const;
  // Calls f(a, face, u) for every face of component a of a nozzle cell, with u its velocity.
  template <class F>
  void forEachFace(const Grid<D>& grid, F&& f) const;
};

// The nozzle of `source` on `grid`. Its wall_radius gives the cylinder the patch's
// cross-section (a patch of n faces: n·Δx wide in 2D, of area n·Δx² in 3D), so that the liquid
// the nozzle holds and the flux the patch lets in describe one jet.
template <int D>
Nozzle<D> nozzleOf(const SourceSpec& source, const Grid<D>& grid);

// Whether the source pours during the substep that starts at `time`.
inline bool pours(const SourceSpec& source, double time) {
  return time >= source.start && time < source.stop;
}

template <int D>
template <class F>
void Nozzle<D>::forEachFace(const Grid<D>& grid, F&& f) const {
  Index<D> lo, hi;
  cellBox(grid, 0.0, lo, hi);
  const float along = static_cast<float>(inward() * speed);
  for (int a = 0; a < D; ++a) {
    Index<D> last = hi - Index<D>::Ones();
    last[a] += 1;  // the faces of cells lo..hi-1 along a, both ends
    forEachIndexInBox<D>(lo, last, [&](const Index<D>& face) {
      Index<D> below = face;
      below[a] -= 1;
      const bool mine = (face[a] < grid.resolution()[a] && holdsCell(grid.cellCenter(face))) ||
                        (below[a] >= 0 && holdsCell(grid.cellCenter(below)));
      if (mine) f(a, face, a == axis ? along : 0.0f);
    });
  }
}

}  // namespace bubblesim::cpu
