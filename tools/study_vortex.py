#!/usr/bin/python3
"""Single vortex ("vortex in a box", docs/references.md §2): a disk stretched by a reversing vortex.

Runs configs/validation/vortex_in_box.json for each tracker, period T and resolution (through
--set overrides), reads the disk's level set at t = T from the last frame's .vdb and compares it
with the initial disk:

  H(phi)      = clamp(1/2 - phi/dx, 0, 1) per cell, the one-cell ramp the report's volumes use
  A           = sum over the cells of H(phi) dx^2;   A0 the same for the exact initial disk
  area change = (A(T) - A0) / A0                     (signed; docs/references.md §2)
  L1 error    = sum over the cells of |H(phi(T)) - H(phi_exact)| dx^2   (docs/references.md §2's
                 integral of |H(phi) - H(phi_exact)|; also given divided by the perimeter 2 pi R,
                 a mean distance between the two interfaces)

phi_exact is the signed distance to the circle R = 0.15 around (0.5, 0.75) at the cell centres.
Particle counts come from report.json when the tracker reports them (a "<stage>.particles"
diagnostic of the last frame), else they are left blank. Writes <out>/vortex_in_box.csv, .md
and .png.

usage: study_vortex.py BUBBLESIM [--trackers levelset,mlsls] [--resolutions 64,128,256]
                       [--periods 8,2] [--out docs/validation] [--threads N] [--machine TEXT]
                       [--max-seconds S] [--set POINTER=VALUE ...]
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import study_common  # noqa: E402  (machine description)

try:
    import pyopenvdb as vdb
except ImportError:
    print("study_vortex: needs pyopenvdb (Debian python3-openvdb) for /usr/bin/python3",
          file=sys.stderr)
    raise

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENE = os.path.join(ROOT, "configs", "validation", "vortex_in_box.json")
CENTRE, RADIUS = (0.5, 0.75), 0.15
FRAMES_PER_SECOND = 4  # the scene's fps: frames = 4 T, the last one at t = T


def velocity(period):
    """The docs/references.md §2 field for period T: u = -d(psi)/dy, v = d(psi)/dx."""
    c = f"cos(pi*t/{period:g})"
    return (f"-sin(pi*x)^2 * sin(2*pi*y) * {c}", f"sin(pi*y)^2 * sin(2*pi*x) * {c}")


def heaviside(phi, dx):
    return np.clip(0.5 - phi / dx, 0.0, 1.0)


def exact_phi(cells):
    dx = 1.0 / cells
    centres = (np.arange(cells) + 0.5) * dx
    x, y = np.meshgrid(centres, centres, indexing="ij")
    return np.hypot(x - CENTRE[0], y - CENTRE[1]) - RADIUS


def read_disk(path, cells):
    """The disk's level set on the cells (index [i, j]) from a frame file."""
    grids, _ = vdb.readAll(path)
    grid = next(g for g in grids if g.name == "disk")
    values = np.zeros((cells, cells, 1), dtype=np.float32)
    grid.copyToArray(values, ijk=(0, 0, 0))  # inactive voxels read as +-background, sign kept
    return values[:, :, 0].astype(np.float64)


def particle_count(report):
    """Particles at the last frame: the tracker's "<stage>.particles" diagnostic, if it has one."""
    diagnostics = report["frames"][-1].get("diagnostics", {}) if report["frames"] else {}
    if "particle_to_grid.particles" in diagnostics:
        return int(diagnostics["particle_to_grid.particles"])
    counts = [v for k, v in diagnostics.items() if k.endswith(".particles")]
    return int(max(counts)) if counts else None


def stage_share(report, stage):
    """The part of all stage seconds of the run that `stage` took."""
    total = sum(sum(r["stages"].values()) for r in report["frames"])
    return sum(r["stages"].get(stage, 0.0) for r in report["frames"]) / total if total else 0.0


def run_case(binary, tracker, period, cells, out_dir, threads, max_seconds, overrides=()):
    frames = max(1, round(FRAMES_PER_SECOND * period))
    fps = frames / period
    ux, uy = velocity(period)
    # dt <= dx / max|u| = 1/cells: substeps per frame about cells / fps; leave room.
    max_substeps = math.ceil(2 * cells / fps) + 8
    command = [binary, "run", SCENE, "--out", out_dir, "--frames", f"{frames}-{frames}",
               "--set", f"/method/tracker={tracker}", "--set", f"/domain/resolution={cells}",
               "--set", f"/time/frames={frames}", "--set", f"/time/fps={fps!r}",
               "--set", f"/time/max_substeps={max_substeps}",
               "--set", f"/velocity/prescribed/x={ux}", "--set", f"/velocity/prescribed/y={uy}",
               *[a for o in overrides for a in ("--set", o)]]
    if threads:
        command += ["--threads", str(threads)]
    start = time.monotonic()
    try:
        done = subprocess.run(command, capture_output=True, text=True, timeout=max_seconds)
    except subprocess.TimeoutExpired:
        return {"status": f"skipped: longer than {max_seconds:g} s"}
    wall = time.monotonic() - start
    if done.returncode != 0:
        return {"status": f"failed (exit {done.returncode}): {done.stderr.strip()[:200]}"}
    with open(os.path.join(out_dir, "report.json")) as f:
        report = json.load(f)
    final = report["frames"][-1]
    dx = 1.0 / cells
    phi = read_disk(final["file"], cells)
    h_final, h_exact = heaviside(phi, dx), heaviside(exact_phi(cells), dx)
    area0, area = h_exact.sum() * dx * dx, h_final.sum() * dx * dx
    l1 = np.abs(h_final - h_exact).sum() * dx * dx
    disk = next(r for r in final["regions"] if r["name"] == "disk")
    return {"status": "ok", "t": final["time"], "wall_s": wall,
            "substeps": sum(r["substeps"] for r in report["frames"]),
            "sampling_share": stage_share(report, "prescribed_velocity"),
            "stage_s": {k: sum(r["stages"].get(k, 0.0) for r in report["frames"])
                        for k in final["stages"]},
            "area0": area0, "area": area, "area_change": (area - area0) / area0,
            "report_area_change": (disk["volume"] - area0) / area0, "l1": l1,
            "l1_per_length": l1 / (2 * math.pi * RADIUS), "particles": particle_count(report),
            "phi": phi}


def fmt(value, spec):
    return "" if value is None else format(value, spec)


def load_average():
    try:
        with open("/proc/loadavg") as f:
            return f.read().split()[0]
    except OSError:
        return "?"


def write_outputs(results, args, machine, loads):
    os.makedirs(args.out, exist_ok=True)
    columns = ["tracker", "period", "cells", "status", "t", "substeps", "wall_s", "area0", "area",
               "area_change", "report_area_change", "l1", "l1_per_length", "particles",
               "sampling_share"]
    with open(os.path.join(args.out, "vortex_in_box.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(columns)
        for r in results:
            w.writerow([r.get(c, "") if r.get(c) is not None else "" for c in columns])

    command = (f"/usr/bin/python3 tools/study_vortex.py {os.path.relpath(args.binary, ROOT)} "
               f"--trackers {args.trackers} --resolutions {args.resolutions} "
               f"--periods {args.periods}" + (f" --threads {args.threads}" if args.threads else ""))
    with open(os.path.join(args.out, "vortex_in_box.md"), "w") as md:
        md.write("# Single vortex (vortex in a box), docs/references.md §2\n\n")
        md.write(f"Produced by `{command}` on {machine} (1-minute load average {loads[0]} at the "
                 f"start, {loads[1]} at the end: the machine is shared, so wall times carry "
                 "other jobs' load).\n\n")
        md.write("Disk R = 0.15 at (0.5, 0.75) in the unit square, "
                 "ψ = sin²(πx) sin²(πy) cos(πt/T)/π, compared at t = T with the initial disk; "
                 "`time.cfl` 1, level-set advection MacCormack (the scene's "
                 "`method.advection`).\n\n")
        md.write("- H(φ) = clamp(1/2 − φ/dx, 0, 1) per cell (the one-cell ramp of the report's "
                 "volumes); A = Σ H(φ) dx², A0 the same for the exact signed distance of the "
                 "initial circle on the same grid.\n")
        md.write("- area change = (A(T) − A0)/A0, from the `disk` level set of the last frame's "
                 ".vdb (the report's region volume gives the same to float rounding).\n")
        md.write("- L1 = Σ |H(φ(T)) − H(φ_exact)| dx², the integral ∫|H(φ) − H(φ_exact)| of "
                 "docs/references.md §2; L1/(2πR) is the mean distance between the two curves.\n")
        md.write("- particles: from report.json when the tracker reports them; blank otherwise. "
                 "wall: the whole `bubblesim run`, including writing the last frame; u share: "
                 "the `prescribed_velocity` stage's part of all stage seconds (sampling the "
                 "expressions).\n\n")
        md.write("| tracker | T | grid | area change | L1 | L1/(2πR) | particles | substeps "
                 "| wall s | u share | status |\n|---|---|---|---|---|---|---|---|---|---|---|\n")
        for r in results:
            md.write(f"| {r['tracker']} | {r['period']:g} | {r['cells']}² | "
                     f"{fmt(r.get('area_change'), '+.2%')} | {fmt(r.get('l1'), '.3e')} | "
                     f"{fmt(r.get('l1_per_length'), '.2e')} | {fmt(r.get('particles'), 'd')} | "
                     f"{fmt(r.get('substeps'), 'd')} | {fmt(r.get('wall_s'), '.1f')} | "
                     f"{fmt(r.get('sampling_share'), '.0%')} | {r['status']} |\n")
    plot(results, args)


def plot(results, args):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib missing: no plot", file=sys.stderr)
        return
    trackers = sorted({r["tracker"] for r in results})
    periods = sorted({r["period"] for r in results}, reverse=True)
    fig, axes = plt.subplots(len(periods), len(trackers), squeeze=False,
                             figsize=(4.2 * len(trackers), 4.2 * len(periods)))
    from matplotlib.lines import Line2D
    theta = np.linspace(0, 2 * np.pi, 400)
    sizes = sorted({r["cells"] for r in results})
    colours = {n: plt.cm.viridis(0.8 * i / max(1, len(sizes) - 1)) for i, n in enumerate(sizes)}
    for row, period in enumerate(periods):
        for col, tracker in enumerate(trackers):
            ax = axes[row][col]
            ax.plot(CENTRE[0] + RADIUS * np.cos(theta), CENTRE[1] + RADIUS * np.sin(theta), "k--",
                    lw=1)
            handles = [Line2D([], [], color="k", ls="--", lw=1, label="exact")]
            for r in results:
                if r["tracker"] != tracker or r["period"] != period or "phi" not in r:
                    continue
                n = r["cells"]
                centres = (np.arange(n) + 0.5) / n
                ax.contour(centres, centres, r["phi"].T, levels=[0.0], linewidths=1.2,
                           colors=[colours[n]])
                handles.append(Line2D([], [], color=colours[n], lw=1.2, label=f"{n}²"))
            # Frame the exact circle and every final interface, squarely.
            lo = np.array([CENTRE[0] - RADIUS, CENTRE[1] - RADIUS])
            hi = np.array([CENTRE[0] + RADIUS, CENTRE[1] + RADIUS])
            for r in results:
                if r["tracker"] == tracker and r["period"] == period and "phi" in r:
                    inside = np.argwhere(r["phi"] < 0)
                    if len(inside):
                        lo = np.minimum(lo, (inside.min(axis=0) + 0.5) / r["cells"])
                        hi = np.maximum(hi, (inside.max(axis=0) + 0.5) / r["cells"])
            middle, half = (lo + hi) / 2, (hi - lo).max() / 2 + 0.03
            ax.set_aspect("equal")
            ax.set_xlim(middle[0] - half, middle[0] + half)
            ax.set_ylim(middle[1] - half, middle[1] + half)
            ax.set_title(f"{tracker}, T = {period:g}, interface at t = T")
            ax.legend(handles=handles, loc="lower left", fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, "vortex_in_box.png"), dpi=110)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("binary")
    parser.add_argument("--trackers", default="levelset,mlsls")
    parser.add_argument("--resolutions", default="64,128,256")
    parser.add_argument("--periods", default="8,2")
    parser.add_argument("--out", default=os.path.join(ROOT, "docs", "validation"))
    parser.add_argument("--threads", type=int)
    parser.add_argument("--machine", help="machine named in the markdown (default: detected)")
    parser.add_argument("--set", action="append", default=[], metavar="POINTER=VALUE",
                        help="a scene override for every run (repeatable)")
    parser.add_argument("--max-seconds", type=float, default=600,
                        help="a run longer than this is stopped and reported as skipped")
    args = parser.parse_args()
    args.binary = os.path.abspath(args.binary)
    results = []
    load_at_start = load_average()
    for tracker in args.trackers.split(","):
        for period in [float(p) for p in args.periods.split(",")]:
            for cells in [int(c) for c in args.resolutions.split(",")]:
                with tempfile.TemporaryDirectory(prefix="vortex_") as tmp:
                    r = run_case(args.binary, tracker, period, cells, tmp, args.threads,
                                 args.max_seconds, args.set)
                r.update({"tracker": tracker, "period": period, "cells": cells})
                results.append(r)
                print(f"{tracker} T={period:g} {cells}^2: {r['status']}"
                      + (f", area change {r['area_change']:+.3%}, L1 {r['l1']:.3e}, "
                         f"wall {r['wall_s']:.1f} s, stages "
                         + ", ".join(f"{k} {v:.1f} s" for k, v in r["stage_s"].items())
                         if r["status"] == "ok" else ""), flush=True)
    write_outputs(results, args, args.machine or study_common.machine_description(),
                  (load_at_start, load_average()))
    return 0 if all(r["status"] == "ok" or r["status"].startswith("skipped") for r in results) \
        else 1


if __name__ == "__main__":
    sys.exit(main())
