#!/usr/bin/python3
"""Writes a dry foam cluster scene: a ball cut into N gas bubbles by the Voronoi cells of N
seeded random sites, in a liquid (as configs/paper/four_bubbles_3d.json is cut into four).

    /usr/bin/python3 tools/make_foam_cluster.py --bubbles 128 --seed 7 \\
        --out configs/paper/merging_bubbles_3d.json

Each bubble is the intersection of the ball, a box around its Voronoi cell (which keeps the
level set it starts with to that box) and the half-spaces on its side of the planes halfway to
its Voronoi neighbours (scipy's Delaunay neighbours of the sites; the other sites are never
closer). The sites are drawn uniformly in the ball, at least --gap of the ball's radius apart
(a dart throw), so the bubbles' sizes vary. The cluster's centre is set off the cells' symmetry
(docs: a film through a row of cell centres would give those cells to no bubble). The rest of
the scene (fluids, time, events) is that of the paper's merging bubbles; see its $comment.
"""
import argparse
import json
import random

import numpy as np
from scipy.spatial import Delaunay, cKDTree

CENTRE = (0.50131, 0.49883, 0.50213)


def sites_in_ball(count, radius, gap, rng):
    """`count` points uniform in the ball of `radius` about CENTRE, pairwise at least gap apart."""
    sites = []
    while len(sites) < count:
        p = np.array([rng.uniform(-radius, radius) for _ in range(3)])
        if np.linalg.norm(p) > 0.9 * radius:
            continue
        p = p + np.array(CENTRE)
        if all(np.linalg.norm(p - q) >= gap for q in sites):
            sites.append(p)
    return np.array(sites)


def neighbours_of(sites):
    """Each site's Delaunay neighbours (the sites whose Voronoi cells can touch its own)."""
    near = [set() for _ in sites]
    for simplex in Delaunay(sites).simplices:
        for a in simplex:
            near[a].update(int(b) for b in simplex if b != a)
    return near


def cell_boxes(sites, radius, samples=64):
    """Each Voronoi cell's bounding box within the ball, from a lattice of points assigned to
    their nearest site, grown by two lattice spacings (so that the box holds the whole cell)."""
    step = 2 * radius / samples
    axis = np.arange(-radius + step / 2, radius, step)
    points = np.stack(np.meshgrid(axis, axis, axis, indexing="ij"), axis=-1).reshape(-1, 3)
    points = points[np.linalg.norm(points, axis=1) <= radius] + np.array(CENTRE)
    nearest = cKDTree(sites).query(points)[1]
    boxes = []
    for i in range(len(sites)):
        mine = points[nearest == i]
        boxes.append((mine.min(axis=0) - 2 * step, mine.max(axis=0) + 2 * step))
    return boxes


def bubble(i, sites, near, radius, box):
    """Bubble i: where the ball, the cell's box and the half-spaces on its side of the planes
    halfway to its neighbours overlap."""
    ball = {"type": "sphere", "center": list(CENTRE), "radius": radius}
    around = {"type": "box", "min": [round(float(v), 6) for v in box[0]],
              "max": [round(float(v), 6) for v in box[1]]}
    sides = []
    for j in sorted(near[i]):
        mid = (sites[i] + sites[j]) / 2
        normal = sites[j] - sites[i]  # a half-space's normal points out of it
        sides.append({"type": "halfspace", "point": [round(float(v), 6) for v in mid],
                      "normal": [round(float(v), 6) for v in normal]})
    return {"name": f"bubble_{i:03d}", "phase": "gas",
            "shape": {"type": "intersection", "shapes": [ball, around] + sides}}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--bubbles", type=int, default=128)
    parser.add_argument("--radius", type=float, default=0.4, help="the ball's radius, m")
    parser.add_argument("--gap", type=float, default=0.25,
                        help="least distance between sites, in units of the mean spacing")
    parser.add_argument("--seed", type=int, default=7)
    parser.add_argument("--out", required=True)
    args = parser.parse_args()
    rng = random.Random(args.seed)
    spacing = (4 / 3 * np.pi * args.radius ** 3 / args.bubbles) ** (1 / 3)
    sites = sites_in_ball(args.bubbles, args.radius, args.gap * spacing, rng)
    near = neighbours_of(sites)
    scene = {
        "$schema": "../schema/scene.schema.json",
        "$comment": [
            f"The paper's merging bubbles in 3D: a dry foam of {args.bubbles} bubbles of varying",
            f"size, a ball of radius {args.radius} cut by the Voronoi cells of {args.bubbles}",
            f"random sites (tools/make_foam_cluster.py --bubbles {args.bubbles} --seed",
            f"{args.seed}), in a liquid. Every 10 frames the smallest bubble merges with the",
            "bubble it touches most (a film that ruptures; /events). The fluids of the four",
            "bubbles (Hysing case 1, no gravity): the films relax towards Plateau's angles while",
            "the cluster coarsens. The levelset tracker with its volume correction, as the other",
            "foams of many regions (docs/validation.md)."
        ],
        "name": "merging_bubbles_3d",
        "dimension": 3,
        "domain": {"origin": [0, 0, 0], "size": [1, 1, 1], "resolution": 128},
        "time": {"fps": 24, "frames": 120, "cfl": 1.0, "max_substeps": 256},
        "gravity": [0, 0, 0],
        "surface_tension": 24.5,
        "phases": {"liquid": {"kind": "liquid", "density": 1000, "viscosity": 10},
                   "gas": {"kind": "gas", "density": 100, "viscosity": 1}},
        "ambient": {"name": "liquid", "phase": "liquid"},
        "regions": [bubble(i, sites, near, args.radius, box)
                    for i, box in enumerate(cell_boxes(sites, args.radius))],
        "events": [{"frame": 10, "merge": "smallest", "every": 10}],
        "boundary": {side: "wall_free_slip" for side in ("x-", "x+", "y-", "y+", "z-", "z+")},
        "output": {"prefix": "merging_bubbles", "grids": {"regions": True}},
        "method": {"tracker": "levelset", "levelset": {"volume_correction": True}},
    }
    with open(args.out, "w") as f:
        json.dump(scene, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
