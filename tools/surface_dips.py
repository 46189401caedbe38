#!/usr/bin/python3
"""Thin protrusions of a region's zero level set (issue #21): for every column of voxels along
each axis direction (-y is the rear of a rising bubble), the position of the first zero crossing
met coming from that side (linear between voxel centres, in cells), and its "dip": how far the
column reaches beyond the mean of its four neighbours. A smooth surface dips by a fraction of a
cell (a sphere of 8 cells: 0.06 at its poles); a one-column spike by about a cell. Columns whose
four neighbours lie more than 1.5 cells apart (a slope steeper than 3/4, the silhouette) are
left out: there the surface does not face the direction.

    /usr/bin/python3 tools/surface_dips.py FRAME.vdb [FRAME.vdb ...] [--grid bubble]
        [--directions -y | all] [--limit CELLS]

Prints per file and direction the largest dip (cells), its column and heights; with --limit,
exits 1 when a dip exceeds it. Needs the region's grid in the frame (output.grids.regions).
"""
import argparse
import sys

import numpy as np
import pyopenvdb as vdb

DIRECTIONS = ("-x", "+x", "-y", "+y", "-z", "+z")


def dense(grid):
    lo, hi = (np.array(c) for c in grid.evalActiveVoxelBoundingBox())
    lo, hi = lo - 2, hi + 2
    values = np.full(tuple(hi - lo + 1), grid.background, dtype=np.float32)
    grid.copyToArray(values, ijk=tuple(int(v) for v in lo))
    return values, lo


def oriented(phi, direction):
    """phi with the direction's axis second and its columns read from the direction's side."""
    axis = "xyz".index(direction[1])
    columns = np.moveaxis(phi, axis, 1)
    return columns[:, ::-1, :] if direction[0] == "+" else columns


def first_crossings(phi):
    """Per column (a, b) along the middle axis: the first zero crossing, in local cells (NaN where
    the column never enters the region or starts inside it)."""
    heights = np.full((phi.shape[0], phi.shape[2]), np.nan)
    for a in range(phi.shape[0]):
        for b in range(phi.shape[2]):
            column = phi[a, :, b]
            inside = np.nonzero(column < 0)[0]
            if len(inside) and inside[0] > 0:
                j = inside[0]
                lo, hi = column[j - 1], column[j]
                heights[a, b] = j - 1 + lo / (lo - hi)
    return heights


def largest_dip(heights):
    """(dip, (a, b), height, neighbours' heights) of the column that reaches out most."""
    best = (0.0, None, None, None)
    for a in range(1, heights.shape[0] - 1):
        for b in range(1, heights.shape[1] - 1):
            around = [heights[a - 1, b], heights[a + 1, b], heights[a, b - 1], heights[a, b + 1]]
            if np.isnan(heights[a, b]) or np.isnan(around).any():
                continue
            if max(around) - min(around) > 1.5:
                continue  # a steep slope or the silhouette, not a face seen from this side
            dip = float(np.mean(around) - heights[a, b])
            if dip > best[0]:
                best = (dip, (a, b), float(heights[a, b]), [float(h) for h in around])
    return best


def dips(phi, directions):
    """{direction: largest_dip(...)} of a dense level set (cells needn't be of unit size)."""
    return {d: largest_dip(first_crossings(oriented(phi, d))) for d in directions}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("frames", nargs="+")
    parser.add_argument("--grid", default="bubble")
    parser.add_argument("--directions", default="-y",
                        help="comma-separated among " + ",".join(DIRECTIONS) + ", or all")
    parser.add_argument("--limit", type=float, help="exit 1 when a dip exceeds this (cells)")
    args = parser.parse_args()
    directions = DIRECTIONS if args.directions == "all" else args.directions.split(",")
    worst = 0.0
    for path in args.frames:
        grids, meta = vdb.readAll(path)
        grid = next((g for g in grids if g.name == args.grid), None)
        if grid is None:
            print(f"surface_dips: {path} has no grid {args.grid!r} (write it with "
                  "output.grids.regions)", file=sys.stderr)
            return 2
        phi, _ = dense(grid)
        for direction, (dip, column, height, around) in dips(phi, directions).items():
            worst = max(worst, dip)
            where = (f"at column {column}, {height:.2f} against "
                     + ", ".join(f"{h:.2f}" for h in around)) if column else "(none)"
            print(f"frame {meta.get('frame')} {args.grid} {direction}: largest dip {dip:.2f} "
                  f"cells {where}")
    if args.limit is not None and worst > args.limit:
        print(f"surface_dips: a dip of {worst:.2f} cells exceeds {args.limit:g}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
