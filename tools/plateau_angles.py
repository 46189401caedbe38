#!/usr/bin/env python3
"""Plateau's first law measured on written frames: the angles at which three films meet.

Usage: tools/plateau_angles.py FRAME.vdb [FRAME.vdb ...] [--gas a,b,...] [--radius R]
                              [--json OUT.json]
Exit status 1 when no junction could be fitted in any frame.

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

In 3D the same is done along the Plateau borders (where three films meet along a line): about
every 4 cells along a border, the border's direction is the one most nearly in the three films'
planes, and the films' points within 1.5 cells of the plane normal to it there give the dihedral
angles as in 2D. Border points with another region within --radius cells (where the border
ends at the liquid or at a fourth bubble) are left out: their films are cut short there. The
109.47 degrees between borders where four meet are not measured yet. Which
regions are gas comes from the output folder's scene.resolved.json (phases'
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
    """The frame's per-region level sets as dense arrays (2D: one voxel layer, as (i, j); 3D:
    (i, j, k)) on one common index box. Returns ({region name: array}, index origin (i, j, k),
    the grids' transform, {name: phase name})."""
    grids, _ = vdb.readAll(path)
    regions = [g for g in grids if g.name != "surface" and g.gridClass == vdb.GridClass.LEVEL_SET]
    if not regions:
        raise SystemExit(f"{path}: no per-region level sets (set output.grids.regions)")
    lo = np.min([g.evalActiveVoxelBoundingBox()[0] for g in regions], axis=0) - 2
    hi = np.max([g.evalActiveVoxelBoundingBox()[1] for g in regions], axis=0) + 2
    flat = lo[2] + 2 == hi[2] - 2  # a 2D frame: one layer of voxels
    if flat:
        lo[2] = hi[2] = lo[2] + 2
    shape = tuple(int(h - l + 1) for l, h in zip(lo, hi))
    phis, phases = {}, {}
    for g in regions:
        a = np.empty(shape, dtype=np.float32)
        g.copyToArray(a, ijk=tuple(int(v) for v in lo))
        phis[g.name] = (a[:, :, 0] if flat else a).astype(np.float64)
        phases[g.name] = g.metadata["phase"] if "phase" in g.metadata else ""
    return phis, tuple(int(v) for v in lo), regions[0].transform, phases


def gas_regions(frame_path, phis, phases, given):
    if given:
        unknown = [n for n in given.split(",") if n not in phis]
        if unknown:
            raise SystemExit(f"{frame_path}: no level set named {', '.join(unknown)} (the frame "
                             f"holds {', '.join(phis)})")
        return given.split(",")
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


def find_junctions(owner, gas_ids, spacing=4.0):
    """Blocks of 2^D cells owned by three distinct gas regions and nothing else: in 2D the
    junctions, in 3D points along the Plateau borders. One entry (centre in index units, the
    three region indices) per group of such blocks within `spacing` cells of its first one."""
    d = owner.ndim
    corners = []
    for corner in np.ndindex(*([2] * d)):
        corners.append(owner[tuple(slice(c, owner.shape[a] - 1 + c) for a, c in enumerate(corner))])
    corners = np.stack(corners)
    ordered = np.sort(corners, axis=0)
    distinct = 1 + (ordered[1:] != ordered[:-1]).sum(axis=0)  # owners per block
    found = {}
    for block in zip(*np.nonzero(distinct == 3)):
        ids = set(corners[(slice(None),) + block].tolist())
        if ids <= gas_ids:
            found.setdefault(tuple(sorted(ids)), []).append(np.array(block, dtype=float) + 0.5)
    junctions = []
    for ids, points in found.items():
        points = np.array(points)
        # Separate groups of one triple (two junctions, or points along a border).
        while len(points):
            near = np.linalg.norm(points - points[0], axis=1) < spacing
            junctions.append((points[near].mean(axis=0), ids))
            points = points[~near]
    return junctions


def film_points(stack, owner, a, b):
    """Zero crossings of (phi_a - phi_b) / 2 along the cell edges whose two cells are owned by
    a and b, in index units of the cell centres (cell (i, j) at (i, j))."""
    d = (stack[a] - stack[b]) / 2
    points = []
    for axis in range(owner.ndim):
        lo = [slice(None)] * owner.ndim
        hi = [slice(None)] * owner.ndim
        lo[axis], hi[axis] = slice(None, -1), slice(1, None)
        o0, o1 = owner[tuple(lo)], owner[tuple(hi)]
        d0, d1 = d[tuple(lo)], d[tuple(hi)]
        edge = ((o0 == a) & (o1 == b)) | ((o0 == b) & (o1 == a))
        for cell in zip(*np.nonzero(edge & (d0 * d1 <= 0) & (d0 != d1))):
            t = d0[cell] / (d0[cell] - d1[cell])
            p = np.array(cell, dtype=float)
            p[axis] += t
            points.append(p)
    return np.array(points).reshape(-1, owner.ndim)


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


def junction_angles(films, centre, radius):
    """The three angles (degrees) between three films (2D point sets) that meet near `centre`,
    and the refined centre: the point closest to the three fitted films' tangent lines."""
    for _ in range(5):
        fits = [fit_film(p, centre, radius) for p in films]
        if any(f is None for f in fits):
            return None, centre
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


def border_slice(films, centre, radius):
    """A Plateau border (3D): its direction near `centre` (the direction most nearly in all three
    films' planes, each plane from the film's points within `radius`), and the films' points
    within 1.5 cells of the plane through `centre` normal to it, in 2D coordinates of that plane
    with `centre` at the origin. None where a film has too few points near."""
    normals = []
    for p in films:
        near = p[np.linalg.norm(p - centre, axis=1) <= radius]
        if len(near) < 6:
            return None
        normals.append(np.linalg.svd(near - near.mean(axis=0))[2][2])
    direction = np.linalg.svd(np.array(normals))[2][2]
    e1 = np.cross(direction, [1.0, 0.0, 0.0] if abs(direction[0]) < 0.9 else [0.0, 1.0, 0.0])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(direction, e1)
    sliced = []
    for p in films:
        q = p - centre
        q = q[np.abs(q @ direction) <= 1.5]
        sliced.append(np.stack([q @ e1, q @ e2], axis=1))
    return sliced, e1, e2


def only_these_near(owner, centre, ids, radius):
    """Whether every cell within `radius` cells of `centre` is owned by one of `ids`."""
    lo = np.maximum(np.floor(centre - radius).astype(int), 0)
    hi = np.minimum(np.ceil(centre + radius).astype(int) + 1, owner.shape)
    box = owner[tuple(slice(a, b) for a, b in zip(lo, hi))]
    grid = np.stack(np.meshgrid(*[np.arange(a, b) for a, b in zip(lo, hi)], indexing="ij"), -1)
    near = np.linalg.norm(grid - centre, axis=-1) <= radius
    return bool(np.isin(box[near], list(ids)).all())


def measure(path, given_gas=None, radius=6.0):
    """Each junction (2D) or Plateau border point (3D, about every 4 cells along the border) of
    three gas regions: the regions, the position in world units and the three angles (degrees;
    dihedral angles in 3D), None where the films could not be fitted."""
    phis, origin, transform, phases = read_level_sets(path)
    names = list(phis)
    gas = gas_regions(path, phis, phases, given_gas)
    owner, stack = owners(phis, names)
    gas_ids = {names.index(n) for n in gas}
    rows = []
    for centre, ids in find_junctions(owner, gas_ids):
        pairs = [(ids[0], ids[1]), (ids[1], ids[2]), (ids[0], ids[2])]
        films = [film_points(stack, owner, a, b) for a, b in pairs]
        if owner.ndim == 2:
            angles, where = junction_angles(films, centre, radius)
        elif not only_these_near(owner, centre, ids, radius):
            continue  # near the border's end (the liquid, a fourth bubble): its films cut short
        else:
            sliced = border_slice(films, centre, radius)
            angles, where = None, centre
            if sliced:
                angles, at = junction_angles(sliced[0], np.zeros(2), radius)
                where = centre + at[0] * sliced[1] + at[1] * sliced[2]
        index = [origin[a] + (where[a] if a < owner.ndim else 0.0) for a in range(3)]
        world = list(transform.indexToWorld(tuple(index)))[:owner.ndim]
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
    worst, fitted = 0.0, 0
    for path in args.frames:
        rows = measure(path, args.gas, args.radius)
        everything[path] = rows
        three_d = bool(rows) and len(rows[0]["position"]) == 3
        what = "points along Plateau borders" if three_d else "junction(s)"
        print(f"{path}: {len(rows)} {what} of three gas regions")
        for r in rows:
            where = ", ".join(f"{x:.4f}" for x in r["position"])
            if r["angles_degrees"] is None:
                print(f"  {'/'.join(r['regions'])} at ({where}): too few film points to fit")
                continue
            fitted += 1
            off = max(abs(a / 120 - 1) for a in r["angles_degrees"])
            worst = max(worst, off)
            angles = ", ".join(f"{a:.1f}" for a in r["angles_degrees"])
            print(f"  {'/'.join(r['regions'])} at ({where}): {angles} degrees "
                  f"(largest {100 * off:.1f}% off 120)")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(everything, f, indent=1)
    if fitted == 0:
        print("no junction of three gas regions could be fitted")
        return 1
    print(f"largest deviation from 120 degrees over {fitted} fitted: {100 * worst:.2f}%")
    return 0


if __name__ == "__main__":
    sys.exit(main())
