#!/usr/bin/python3
"""Cost against region count at a fixed particle count (issue #17): the same bubbles, grouped
into 1, 10, 100 or 1000 regions.

    /usr/bin/python3 tools/bench_region_count.py build/bubblesim [--regions 1,10,100,1000]
        [--grouping compact|strided] [--tracker mlsls] [--resolution 512] [--frames 4]
        [--threads 2] [--out CSV]

The scene: a pool of water in a 2D unit box (or 3D with --dimension 3) holding a lattice of
--bubbles gas circles of one radius (40 x 25 in 2D, 10 x 10 x 10 in 3D), far enough apart that
no two touch. Run N groups them into N regions, each the union of its bubbles, so every run has
the same interfaces, the same particles and the same flow; only the number of regions (level
sets, particle sets, region-table rows) changes. --grouping compact (the default) makes each
region a cluster of neighbours; strided spreads each over the whole box (every N-th bubble). Each run has one substep per frame
(fps above the limits); the first frame, which seeds and first touches memory, is left out. The
table gives seconds per substep for the whole step and for the tracker's stages, and the ratio
to the run with one region (issue #17's target: at most 1.5 from 1 to 1000 regions).
"""
import argparse
import csv
import json
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from study_common import machine_description, timed_run  # noqa: E402

TRACKER_STAGES = ("advect_interfaces", "particle_to_grid", "grid_to_particle", "redistance",
                  "interface_curvature")


def morton(index):
    """The Z-order key of a lattice index: neighbours in the lattice are near in the order."""
    key = 0
    for bit in range(10):
        for a, i in enumerate(index):
            key |= ((i >> bit) & 1) << (bit * len(index) + a)
    return key


def lattice(dimension, bubbles):
    """Centres of the bubbles on a lattice filling the unit box, in Z-order, and their radius."""
    if dimension == 2:
        n = (40, bubbles // 40)
    else:
        side = round(bubbles ** (1 / 3))
        n = (side, side, side)
    step = min(1.0 / m for m in n)
    indices = [(i, j) for j in range(n[1]) for i in range(n[0])] if dimension == 2 else [
        (i, j, k) for k in range(n[2]) for j in range(n[1]) for i in range(n[0])]
    indices.sort(key=morton)
    centres = [tuple((i + 0.5) / m for i, m in zip(index, n)) for index in indices]
    return centres, 0.3 * step


def groups_of(centres, regions, grouping):
    """The bubbles of each region: `compact`, runs of neighbours in Z-order (a region is a
    cluster); `strided`, every regions-th bubble (each region spread over the whole box)."""
    if grouping == "strided":
        return [centres[g::regions] for g in range(regions)]
    size = len(centres) / regions
    return [centres[round(g * size):round((g + 1) * size)] for g in range(regions)]


def scene(dimension, resolution, bubbles, regions, grouping, tracker, frames):
    centres, radius = lattice(dimension, bubbles)
    groups = groups_of(centres, regions, grouping)
    kind = "circle" if dimension == 2 else "sphere"
    return {
        "name": f"region_count_{regions}",
        "dimension": dimension,
        "domain": {"size": [1.0] * dimension, "resolution": resolution},
        "time": {"fps": 10000, "frames": frames},
        "gravity": [0.0, -0.1] + ([0.0] if dimension == 3 else []),
        "surface_tension": 0.001,
        "phases": {"water": {"kind": "liquid", "density": 1000, "viscosity": 0.01},
                   "air": {"kind": "gas", "density": 100, "viscosity": 0.001}},
        "ambient": {"name": "pool", "phase": "water"},
        "regions": [{"name": f"g{g}", "phase": "air",
                     "shape": {"type": "union", "shapes": [
                         {"type": kind, "center": list(c), "radius": radius} for c in group]}}
                    for g, group in enumerate(groups)],
        "output": {"grids": {"surface": True}},
        "method": {"tracker": tracker},
    }


def per_substep(report):
    """Seconds per substep by stage over every frame but the first."""
    frames = report["frames"][1:]
    substeps = sum(f["substeps"] for f in frames)
    totals = {}
    for f in frames:
        for stage, seconds in f["stages"].items():
            totals[stage] = totals.get(stage, 0.0) + seconds
    return {k: v / substeps for k, v in totals.items()}, substeps


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("binary")
    parser.add_argument("--regions", default="1,10,100,1000")
    parser.add_argument("--bubbles", type=int, default=1000)
    parser.add_argument("--dimension", type=int, choices=(2, 3), default=2)
    parser.add_argument("--resolution", type=int, default=512)
    parser.add_argument("--grouping", choices=("compact", "strided"), default="compact")
    parser.add_argument("--tracker", default="mlsls")
    parser.add_argument("--frames", type=int, default=4)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--out", default="")
    args = parser.parse_args()
    rows = []
    print(f"# {machine_description()}, {args.threads} threads; {args.bubbles} bubbles, "
          f"{args.dimension}D {args.resolution}^{args.dimension}, {args.grouping} regions, "
          f"{args.tracker}")
    print(f"{'regions':>8}{'s/substep':>11}{'tracker s':>11}{'ratio':>8}{'tracker ratio':>15}"
          f"{'particles':>11}{'interface MiB':>15}")
    base = None
    for n in (int(v) for v in args.regions.split(",")):
        with tempfile.TemporaryDirectory(prefix="bubblesim_regions_") as out:
            path = os.path.join(out, "scene.json")
            with open(path, "w") as f:
                json.dump(scene(args.dimension, args.resolution, args.bubbles, n, args.grouping,
                                args.tracker, args.frames), f)
            command = [args.binary, "run", path, "--out", os.path.join(out, "run"),
                       "--threads", str(args.threads), "--backend", "cpu",
                       "--frames", f"{args.frames}-{args.frames}"]
            failure, wall = timed_run(command, 3600)
            if failure:
                print(f"{n:>8}  {failure}")
                continue
            with open(os.path.join(out, "run", "report.json")) as f:
                report = json.load(f)
        stages, substeps = per_substep(report)
        step = sum(stages.values())
        tracker = sum(v for k, v in stages.items() if k in TRACKER_STAGES)
        last = report["frames"][-1]
        particles = last["memory"].get("particle_bytes", 0)
        interfaces = last["memory"]["interface_bytes"] / 2 ** 20
        if base is None:
            base = (step, tracker)
        row = {"regions": n, "bubbles": args.bubbles, "dimension": args.dimension,
               "resolution": args.resolution, "grouping": args.grouping,
               "tracker": args.tracker,
               "threads": args.threads, "substeps_timed": substeps,
               "seconds_per_substep": step, "tracker_seconds_per_substep": tracker,
               "ratio": step / base[0], "tracker_ratio": tracker / base[1],
               "particle_bytes": particles, "interface_mib": interfaces, "wall_s": wall}
        row.update({f"s_{k}": v for k, v in stages.items()})
        rows.append(row)
        print(f"{n:>8}{step:>11.4f}{tracker:>11.4f}{row['ratio']:>8.2f}"
              f"{row['tracker_ratio']:>15.2f}{particles:>11}{interfaces:>15.2f}")
    if args.out and rows:
        keys = sorted({k for r in rows for k in r}, key=lambda k: (k.startswith("s_"), k))
        with open(args.out, "w", newline="") as f:
            f.write(f"# {machine_description()}, {args.threads} threads; "
                    f"tools/bench_region_count.py\n")
            w = csv.DictWriter(f, fieldnames=keys)
            w.writeheader()
            w.writerows(rows)


if __name__ == "__main__":
    main()
