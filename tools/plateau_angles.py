#!/usr/bin/env python3
"""Plateau's first law measured on written frames: the angles at which three films meet.

Usage: tools/plateau_angles.py FRAME.vdb [FRAME.vdb ...] [--gas a,b,...] [--radius R]
                              [--json OUT.json]

A film is where two gas regions meet: the zero level of (phi_a - phi_b) / 2 between the cells
that a and b own. A junction is where three gas regions own the cells around one point; there
three films of tension 2 sigma each meet, and Plateau's law says at 120 degrees (docs/validation.md,
"Plateau's laws"). Junctions that the liquid touches (two bubbles and the liquid, a Plateau
border whose liquid wedge closes towards 0 degrees) are not counted.

Only the frame's level sets are read (output.grids.regions), never the simulation's state. Near a
junction each film is a curve; its tangent there comes from a least-squares parabola through the
film's zero crossings between 1.5 cells and --radius cells from the junction, in the film's own
frame, and the junction itself is refined to the point closest to the three fitted films (a
tangent taken from a chord at a fixed distance is off by tens of degrees on curved films).

2D frames only (one voxel layer); the 3D dihedral angles along Plateau borders are not measured
here yet. Which regions are gas comes from the output folder's scene.resolved.json (phases'
kind); --gas overrides it.
"""
import argparse
import json
import math
import os
import sys

import numpy as np

try:
    import pyopenvdb as vdb
except ImportError:  # Debian's python3-openvdb
    import openvdb as vdb


def read_level_sets(path):
    """The frame's per-region level sets as dense 2D arrays on one common index box.
    Returns ({region name: array}, index origin (i, j, k), the grids' transform,
    {name: phase name})."""
    grids, _ = vdb.readAll(path)
    regions = [g for g in grids if g.name != "surface" and g.gridClass == vdb.GridClass.LEVEL_SET]
    if not regions:
        raise SystemExit(f"{path}: no per-region level sets (set output.grids.regions)")
    lo = np.min([g.evalActiveVoxelBoundingBox()[0] for g in regions], axis=0) - 2
    hi = np.max([g.evalActiveVoxelBoundingBox()[1] for g in regions], axis=0) + 2
    if lo[2] + 2 != hi[2] - 2:
        raise SystemExit(f"{path}: a 3D frame; this script measures 2D frames only")
    shape = (hi[0] - lo[0] + 1, hi[1] - lo[1] + 1, 1)
    phis, phases = {}, {}
    for g in regions:
        a = np.empty(shape, dtype=np.float32)
        g.copyToArray(a, ijk=(int(lo[0]), int(lo[1]), int(lo[2] + 2)))
        phis[g.name] = a[:, :, 0].astype(np.float64)
        phases[g.name] = g.metadata["phase"] if "phase" in g.metadata else ""
    return phis, (int(lo[0]), int(lo[1]), int(lo[2] + 2)), regions[0].transform, phases


def gas_regions(frame_path, phis, phases, given):
    if given:
        return [n for n in given.split(",") if n in phis]
    scene_path = os.path.join(os.path.dirname(os.path.abspath(frame_path)), "scene.resolved.json")
    if not os.path.isfile(scene_path):
        raise SystemExit(f"{frame_path}: no scene.resolved.json beside it; name the gas regions "
                         "with --gas")
    with open(scene_path) as f:
        kinds = {name: p["kind"] for name, p in json.load(f)["phases"].items()}
    return [n for n in phis if kinds.get(phases.get(n)) == "gas"]


def owners(phis, names):
    """Index of the region with the smallest level set in each cell (chi), over `names`."""
    stack = np.stack([phis[n] for n in names])
    return np.argmin(stack, axis=0), stack


def find_junctions(owner, gas_ids):
    """Groups of 2x2 cells owned by three distinct gas regions and nothing else: one entry
    (centre in index units, the three region indices) per connected group."""
    corners = np.stack([owner[:-1, :-1], owner[1:, :-1], owner[:-1, 1:], owner[1:, 1:]])
    found = {}
    for i, j in zip(*np.nonzero(np.ones(corners.shape[1:], dtype=bool))):
        ids = set(corners[:, i, j].tolist())
        if len(ids) == 3 and ids <= gas_ids:
            found.setdefault(tuple(sorted(ids)), []).append((i + 1.0, j + 1.0))
    junctions = []
    for ids, points in found.items():
        points = np.array(points)
        # Split far-apart groups of one triple (two junctions of the same three regions).
        while len(points):
            near = np.linalg.norm(points - points[0], axis=1) < 4.0
            junctions.append((points[near].mean(axis=0), ids))
            points = points[~near]
    return junctions


def film_points(stack, owner, a, b):
    """Zero crossings of (phi_a - phi_b) / 2 along the cell edges whose two cells are owned by
    a and b, in index units of the cell centres (cell (i, j) at (i, j))."""
    d = (stack[a] - stack[b]) / 2
    points = []
    for axis in (0, 1):
        lo = [slice(None), slice(None)]
        hi = [slice(None), slice(None)]
        lo[axis], hi[axis] = slice(None, -1), slice(1, None)
        o0, o1 = owner[tuple(lo)], owner[tuple(hi)]
        d0, d1 = d[tuple(lo)], d[tuple(hi)]
        edge = ((o0 == a) & (o1 == b)) | ((o0 == b) & (o1 == a))
        for i, j in zip(*np.nonzero(edge & (d0 * d1 <= 0) & (d0 != d1))):
            t = d0[i, j] / (d0[i, j] - d1[i, j])
            p = np.array([i, j], dtype=float)
            p[axis] += t
            points.append(p)
    return np.array(points).reshape(-1, 2)


def fit_film(points, centre, radius):
    """A parabola through the film points between 1.5 and `radius` cells of `centre`, in the
    frame of their principal direction. Returns a function giving, for a point q, the closest
    point of the fit and the unit tangent there pointing away from the junction, or None when
    too few points are near."""
    r = np.linalg.norm(points - centre, axis=1)
    near = points[(r >= 1.5) & (r <= radius)]
    if len(near) < 4:
        return None
    mean = near.mean(axis=0)
    _, _, vt = np.linalg.svd(near - mean)
    u, v = vt[0], vt[1]
    if np.dot(mean - centre, u) < 0:
        u = -u  # u points from the junction along the film
    s = (near - centre) @ u
    h = (near - centre) @ v
    c2, c1, c0 = np.polyfit(s, h, 2)

    def closest(q):
        sq = float(np.dot(q - centre, u))
        for _ in range(20):  # Newton on the squared distance to (s, c0 + c1 s + c2 s^2)
            hs, dh = c0 + c1 * sq + c2 * sq * sq, c1 + 2 * c2 * sq
            point = centre + sq * u + hs * v
            g = np.dot(point - q, u + dh * v)
            dg = np.dot(u + dh * v, u + dh * v) + np.dot(point - q, 2 * c2 * v)
            if dg <= 0:
                break
            sq -= g / dg
        hs, dh = c0 + c1 * sq + c2 * sq * sq, c1 + 2 * c2 * sq
        tangent = u + dh * v
        return centre + sq * u + hs * v, tangent / np.linalg.norm(tangent)

    return closest


def junction_angles(stack, owner, centre, ids, radius):
    """The three angles (degrees) between the films of one junction, and its refined centre."""
    pairs = [(ids[0], ids[1]), (ids[1], ids[2]), (ids[0], ids[2])]
    films = [film_points(stack, owner, a, b) for a, b in pairs]
    for _ in range(5):
        fits = [fit_film(p, centre, radius) for p in films]
        if any(f is None for f in fits):
            return None, centre
        # The point closest to the three films' tangent lines.
        lines = [f(centre) for f in fits]
        m, rhs = np.zeros((2, 2)), np.zeros(2)
        for point, tangent in lines:
            n = np.array([-tangent[1], tangent[0]])
            m += np.outer(n, n)
            rhs += n * np.dot(n, point)
        moved = np.linalg.solve(m, rhs)
        if np.linalg.norm(moved - centre) > radius:
            return None, centre
        done = np.linalg.norm(moved - centre) < 1e-6
        centre = moved
        if done:
            break
    tangents = [f(centre)[1] for f in fits]
    headings = sorted(math.atan2(t[1], t[0]) for t in tangents)
    gaps = [headings[1] - headings[0], headings[2] - headings[1],
            2 * math.pi - (headings[2] - headings[0])]
    return [math.degrees(g) for g in gaps], centre


def measure(path, given_gas=None, radius=6.0):
    phis, origin, transform, phases = read_level_sets(path)
    names = list(phis)
    gas = gas_regions(path, phis, phases, given_gas)
    owner, stack = owners(phis, names)
    gas_ids = {names.index(n) for n in gas}
    rows = []
    for centre, ids in find_junctions(owner, gas_ids):
        angles, where = junction_angles(stack, owner, centre, ids, radius)
        index = (origin[0] + where[0], origin[1] + where[1], origin[2])
        world = list(transform.indexToWorld(index))[:2]
        rows.append({"regions": [names[i] for i in ids], "position": world,
                     "angles_degrees": angles})
    return rows


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("frames", nargs="+")
    parser.add_argument("--gas", help="comma-separated gas region names (default: from "
                        "scene.resolved.json beside the frame)")
    parser.add_argument("--radius", type=float, default=6.0,
                        help="film points used up to this many cells from a junction (6)")
    parser.add_argument("--json", help="write the junctions of every frame to this file")
    args = parser.parse_args()
    everything = {}
    worst = 0.0
    for path in args.frames:
        rows = measure(path, args.gas, args.radius)
        everything[path] = rows
        print(f"{path}: {len(rows)} junction(s) of three gas regions")
        for r in rows:
            if r["angles_degrees"] is None:
                print(f"  {'/'.join(r['regions'])} at ({r['position'][0]:.4f}, "
                      f"{r['position'][1]:.4f}): too few film points to fit")
                continue
            off = max(abs(a / 120 - 1) for a in r["angles_degrees"])
            worst = max(worst, off)
            angles = ", ".join(f"{a:.1f}" for a in r["angles_degrees"])
            print(f"  {'/'.join(r['regions'])} at ({r['position'][0]:.4f}, "
                  f"{r['position'][1]:.4f}): {angles} degrees (largest {100 * off:.1f}% off 120)")
    print(f"largest deviation from 120 degrees: {100 * worst:.2f}%")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(everything, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
