#!/usr/bin/python3
"""The rear of a 3D bubble in a frame (issue #21, the rear spike): for every column (i, k) of
voxels, the height of the lowest zero crossing of the region's level set (linear between voxel
centres, in cells), and its largest "dip": how far a column reaches below the mean of its four
neighbours. A smooth bottom dips by a fraction of a cell (a sphere of 8 cells: 0.06 at its
lowest point); a one-column spike by about a cell. Columns on the steep silhouette (a neighbour
1.5 cells away or more, with a dip under 1) are left out.

    /usr/bin/python3 tools/rear_profile.py FRAME.vdb [FRAME.vdb ...] [--grid bubble]

Prints per file: frame, the largest dip (cells), its column and heights. Needs the region's grid
in the frame (output.grids.regions).
"""
import argparse
import sys

import numpy as np
import pyopenvdb as vdb


def dense(grid):
    lo, hi = (np.array(c) for c in grid.evalActiveVoxelBoundingBox())
    lo, hi = lo - 2, hi + 2
    values = np.full(tuple(hi - lo + 1), grid.background, dtype=np.float32)
    grid.copyToArray(values, ijk=tuple(int(v) for v in lo))
    return values, lo


def rear_heights(phi):
    """Per column (i, k): the lowest zero crossing along j, in local cells; NaN where none."""
    heights = np.full((phi.shape[0], phi.shape[2]), np.nan)
    for i in range(phi.shape[0]):
        for k in range(phi.shape[2]):
            column = phi[i, :, k]
            inside = np.nonzero(column < 0)[0]
            if len(inside) and inside[0] > 0:
                j = inside[0]
                a, b = column[j - 1], column[j]
                heights[i, k] = j - 1 + a / (a - b)
    return heights


def largest_dip(heights):
    """(dip, (i, k), height, neighbours' heights) of the column that dips most, local cells."""
    best = (0.0, None, None, None)
    for i in range(1, heights.shape[0] - 1):
        for k in range(1, heights.shape[1] - 1):
            around = [heights[i - 1, k], heights[i + 1, k], heights[i, k - 1], heights[i, k + 1]]
            if np.isnan(heights[i, k]) or np.isnan(around).any():
                continue
            dip = float(np.mean(around) - heights[i, k])
            if max(abs(h - heights[i, k]) for h in around) > 1.5 and dip < 1.0:
                continue  # the silhouette, not the bottom
            if dip > best[0]:
                best = (dip, (i, k), float(heights[i, k]), [float(h) for h in around])
    return best


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("frames", nargs="+")
    parser.add_argument("--grid", default="bubble")
    args = parser.parse_args()
    for path in args.frames:
        grids, meta = vdb.readAll(path)
        grid = next((g for g in grids if g.name == args.grid), None)
        if grid is None:
            print(f"rear_profile: {path} has no grid {args.grid!r} (write it with "
                  "output.grids.regions)", file=sys.stderr)
            return 1
        phi, lo = dense(grid)
        dip, column, height, around = largest_dip(rear_heights(phi))
        if column is None:
            print(f"frame {meta.get('frame')}: no dip")
            continue
        print(f"frame {meta.get('frame')}: largest rear dip {dip:.2f} cells at column "
              f"({column[0] + lo[0]}, {column[1] + lo[2]}), height {height + lo[1]:.2f} against "
              + ", ".join(f"{h + lo[1]:.2f}" for h in around))
    return 0


if __name__ == "__main__":
    sys.exit(main())
