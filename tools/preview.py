#!/usr/bin/python3
"""A quick look at a frame without a renderer (issue #21): a PNG of one slice of every level set
in FRAME.vdb, the inside of each region in its own colour with its zero level drawn, titled with
the scene, the frame and the time from the file's metadata.

    /usr/bin/python3 tools/preview.py FRAME.vdb [--out FRAME.png] [--axis z] [--index K]

2D frames show their one layer; 3D frames the slice normal to --axis (default z, in the voxel
axes) at --index (default the middle of the grids' extent). The picture is in voxel
coordinates: with output.up_axis "z" the voxels are the scene's, only the transform turns.
With per-region grids (output.grids.regions) each region is coloured, the ambient left white;
otherwise `surface` alone. Needs /usr/bin/python3 with numpy, pyopenvdb and matplotlib (the
packages tools/setup.sh installs).
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pyopenvdb as vdb  # noqa: E402

AXES = "xyz"


def level_sets(path):
    """The file's level-set grids, regions first (the ambient, region_id 0, left out), then
    `surface` only when there are no region grids; and the file metadata."""
    grids, meta = vdb.readAll(path)
    level = [g for g in grids if g.gridClass == vdb.GridClass.LEVEL_SET]
    regions = [g for g in level if g.name != "surface" and g.metadata.get("region_id", 0) != 0]
    chosen = sorted(regions, key=lambda g: g.metadata.get("region_id", 0)) or \
        [g for g in level if g.name == "surface"]
    return chosen, meta


def extent(grids):
    """The union of the grids' active bounding boxes, (lo, hi) inclusive."""
    boxes = [g.evalActiveVoxelBoundingBox() for g in grids]
    lo = np.min([b[0] for b in boxes], axis=0)
    hi = np.max([b[1] for b in boxes], axis=0)
    return lo, hi


def dense(grid, lo, hi):
    """The grid's values over lo..hi (inside reads -background after the signed flood fill)."""
    array = np.full(tuple(hi - lo + 1), grid.background, dtype=np.float32)
    grid.copyToArray(array, ijk=tuple(int(v) for v in lo))
    return array


def cut(array, axis, index):
    """The 2D slice of a 3D array normal to `axis` at local `index`, as (rows, columns) for
    imshow with the first remaining axis across and the second up."""
    return np.take(array, index, axis=axis).T


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("frame")
    parser.add_argument("--out", help="PNG path (default: the frame's path with .png)")
    parser.add_argument("--axis", default="z", choices=list(AXES))
    parser.add_argument("--index", type=int, help="voxel index of the slice along --axis")
    args = parser.parse_args()
    grids, meta = level_sets(args.frame)
    if not grids:
        print(f"preview: {args.frame} holds no level set", file=sys.stderr)
        return 1
    lo, hi = extent(grids)
    axis = AXES.index(args.axis)
    index = args.index if args.index is not None else (int(lo[axis]) + int(hi[axis])) // 2
    if not lo[axis] <= index <= hi[axis]:
        print(f"preview: --index {index} is outside the grids' {args.axis} extent "
              f"{lo[axis]}..{hi[axis]}", file=sys.stderr)
        return 1
    across = [a for a in range(3) if a != axis]
    figure, ax = plt.subplots(figsize=(6, 6 * (hi[across[1]] - lo[across[1]] + 1)
                                       / (hi[across[0]] - lo[across[0]] + 1)))
    colours = plt.get_cmap("tab10")
    box = (lo[across[0]] - 0.5, hi[across[0]] + 0.5, lo[across[1]] - 0.5, hi[across[1]] + 0.5)
    ax.set_facecolor("white")
    for n, grid in enumerate(grids):
        phi = cut(dense(grid, lo, hi), axis, index - int(lo[axis]))
        colour = colours(n % 10)
        inside = np.ma.masked_where(phi >= 0, np.ones_like(phi))
        ax.imshow(inside, origin="lower", extent=box, cmap=matplotlib.colors.ListedColormap([colour]),
                  alpha=0.6, interpolation="nearest")
        if phi.min() < 0 < phi.max():
            ys, xs = np.mgrid[lo[across[1]]:hi[across[1]] + 1, lo[across[0]]:hi[across[0]] + 1]
            ax.contour(xs, ys, phi, levels=[0.0], colors=[colour], linewidths=1.2)
        ax.plot([], [], color=colour, label=grid.name)
    ax.set_xlim(box[0], box[1])
    ax.set_ylim(box[2], box[3])
    ax.set_xlabel(f"voxel {AXES[across[0]]}")
    ax.set_ylabel(f"voxel {AXES[across[1]]}")
    ax.set_aspect("equal")
    ax.legend(loc="upper right", fontsize=8)
    where = "" if lo[axis] == hi[axis] else f", {args.axis} = {index}"
    ax.set_title(f"{meta.get('scene_name', '?')}: frame {meta.get('frame', '?')}, "
                 f"t = {meta.get('time', float('nan')):.4g} s{where}")
    out = args.out or os.path.splitext(args.frame)[0] + ".png"
    figure.savefig(out, dpi=100, bbox_inches="tight")
    print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
