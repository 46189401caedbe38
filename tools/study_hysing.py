#!/usr/bin/env python3
"""Hysing et al. 2009 test case 1 (docs/references.md §1): a 2D bubble rising in a viscous liquid.

Runs configs/validation/hysing_case1.json at the given resolutions, reads each run's
report.json (per frame: the bubble's area, centroid, mean velocity and perimeter) and compares
c_min, t(c_min), V_max, t(V_max), y_c(3) with the reference table and V_c(t) with the MooNMD
series. Writes <out>/hysing_case1.csv, <out>/hysing_case1.md and <out>/hysing_case1.png.

usage: study_hysing.py BUBBLESIM [--resolutions 40,80,160] [--out docs/validation] [--threads N]
           [--tracker levelset|mlsls] [--set /ptr=value ...] [--label NAME]

--set edits the scene of every run; --label then names the output files hysing_case1_<NAME>.*
"""
import argparse
import json
import math
import os
import platform
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENE = os.path.join(ROOT, "configs", "validation", "hysing_case1.json")
SERIES = os.path.join(ROOT, "tests", "data", "hysing2009_case1_moonmd_series.txt")
# docs/references.md §1: the three codes at their finest grids.
REFERENCE = {
    "c_min": {"TP2D": 0.9013, "FreeLIFE": 0.9011, "MooNMD": 0.9013},
    "t_c_min": {"TP2D": 1.9041, "FreeLIFE": 1.8750, "MooNMD": 1.9000},
    "v_max": {"TP2D": 0.2417, "FreeLIFE": 0.2421, "MooNMD": 0.2417},
    "t_v_max": {"TP2D": 0.9213, "FreeLIFE": 0.9313, "MooNMD": 0.9239},
    "y_c_3": {"TP2D": 1.0813, "FreeLIFE": 1.0799, "MooNMD": 1.0817},
}


def run_case(binary, cells, out_dir, threads=None, extra=()):
    """Runs the scene at `cells` cells across; returns (time series, wall seconds)."""
    command = [binary, "run", SCENE, "--out", out_dir, "--set", f"/domain/resolution={cells}",
               "--set", "/output/grids/surface=false", *extra]
    if threads:
        command += ["--threads", str(threads)]
    start = time.monotonic()
    done = subprocess.run(command, capture_output=True, text=True)
    wall = time.monotonic() - start
    if done.returncode != 0:
        raise RuntimeError(f"{' '.join(command)} exited {done.returncode}:\n{done.stderr}")
    with open(os.path.join(out_dir, "report.json")) as f:
        report = json.load(f)
    return bubble_series(report), wall


def bubble_series(report):
    """Per frame: t, circularity, y_c, V_c of the region named "bubble"."""
    rows = [{"t": 0.0, "c": 1.0, "y": 0.5, "v": 0.0}]
    for frame in report["frames"]:
        bubble = next(r for r in frame["regions"] if r["name"] == "bubble")
        area, perimeter = bubble["volume"], bubble.get("perimeter", 0.0)
        d_a = 2.0 * math.sqrt(area / math.pi)
        rows.append({"t": frame["time"], "c": math.pi * d_a / perimeter if perimeter else float("nan"),
                     "y": bubble["centroid"][1], "v": bubble["mean_velocity"][1]})
    return rows


def extremum(rows, key, pick):
    """Value and time of the extremum of `key`, refined by a parabola through the three samples."""
    i = pick(range(len(rows)), key=lambda k: rows[k][key])
    if 0 < i < len(rows) - 1:
        (t0, y0), (t1, y1), (t2, y2) = [(rows[k]["t"], rows[k][key]) for k in (i - 1, i, i + 1)]
        denominator = (t0 - t1) * (t0 - t2) * (t1 - t2)
        a = (t2 * (y1 - y0) + t1 * (y0 - y2) + t0 * (y2 - y1)) / denominator
        b = (t2 * t2 * (y0 - y1) + t1 * t1 * (y2 - y0) + t0 * t0 * (y1 - y2)) / denominator
        if a != 0:
            t = -b / (2 * a)
            if t0 <= t <= t2:
                c = y0 - a * t0 * t0 - b * t0
                return a * t * t + b * t + c, t
    return rows[i][key], rows[i]["t"]


def interpolate(rows, key, t):
    for a, b in zip(rows, rows[1:]):
        if a["t"] <= t <= b["t"]:
            w = (t - a["t"]) / (b["t"] - a["t"]) if b["t"] > a["t"] else 0.0
            return (1 - w) * a[key] + w * b[key]
    return rows[-1][key]


def load_series(path=SERIES):
    series = []
    with open(path) as f:
        for line in f:
            parts = line.split()
            if len(parts) >= 5:
                series.append({"t": float(parts[0]), "c": float(parts[2]), "y": float(parts[3]),
                               "v": float(parts[4])})
    return series


def figures(rows, series):
    c_min, t_c_min = extremum(rows, "c", min)
    v_max, t_v_max = extremum(rows, "v", max)
    y_c_3 = interpolate(rows, "y", 3.0)
    inside = [s for s in series if s["t"] <= rows[-1]["t"]]
    diff2 = sum((interpolate(rows, "v", s["t"]) - s["v"]) ** 2 for s in inside)
    ref2 = sum(s["v"] ** 2 for s in inside)
    return {"c_min": c_min, "t_c_min": t_c_min, "v_max": v_max, "t_v_max": t_v_max,
            "y_c_3": y_c_3, "v_l2_relative": math.sqrt(diff2 / ref2) if ref2 else float("nan")}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("binary")
    parser.add_argument("--resolutions", default="40,80,160")
    parser.add_argument("--out", default=os.path.join(ROOT, "docs", "validation"))
    parser.add_argument("--threads", type=int)
    parser.add_argument("--tracker", default="levelset", choices=["levelset", "mlsls"])
    parser.add_argument("--set", action="append", default=[], dest="sets")
    parser.add_argument("--label", default="")
    args = parser.parse_args()
    if args.sets and not args.label:
        parser.error("--set needs a --label, so that the edited runs do not replace the files "
                     "of the scene as it is")
    # levelset keeps the historical file names; other trackers get a suffix.
    stem = "hysing_case1" + ("" if args.tracker == "levelset" else "_" + args.tracker)
    if args.label:
        stem += "_" + args.label
    edits = tuple(x for s in args.sets for x in ("--set", s))
    series = load_series()
    os.makedirs(args.out, exist_ok=True)
    results = []
    for cells in [int(c) for c in args.resolutions.split(",")]:
        with tempfile.TemporaryDirectory() as tmp:
            rows, wall = run_case(args.binary, cells, tmp, args.threads,
                                  ("--set", f"/method/tracker={args.tracker}", *edits))
        f = figures(rows, series)
        f.update({"h": f"1/{cells}", "cells": cells, "wall_s": wall, "rows": rows})
        results.append(f)
        print(f"h=1/{cells}: c_min {f['c_min']:.4f} at {f['t_c_min']:.3f}, V_max {f['v_max']:.4f} "
              f"at {f['t_v_max']:.3f}, y_c(3) {f['y_c_3']:.4f}, |V-V_MooNMD|/|V| "
              f"{f['v_l2_relative']:.3e}, wall {wall:.1f} s", flush=True)

    keys = ["c_min", "t_c_min", "v_max", "t_v_max", "y_c_3"]
    with open(os.path.join(args.out, stem + ".csv"), "w") as out:
        out.write("h,cells,wall_s," + ",".join(keys) + ",v_l2_relative\n")
        for r in results:
            out.write(f"{r['h']},{r['cells']},{r['wall_s']:.2f}," +
                      ",".join(f"{r[k]:.5f}" for k in keys) + f",{r['v_l2_relative']:.5e}\n")
    machine = f"{platform.node()} ({os.cpu_count()} cores)"
    with open(os.path.join(args.out, stem + ".md"), "w") as md:
        md.write(f"# Hysing et al. 2009, test case 1 (2D rising bubble), {args.tracker}\n\n")
        md.write(f"Produced by `tools/study_hysing.py {os.path.basename(args.binary)} --resolutions "
                 f"{args.resolutions} --tracker {args.tracker}"
                 + "".join(f" --set {e}" for e in args.sets)
                 + (f" --label {args.label}" if args.label else "")
                 + f"` on {machine}, threads "
                 f"{args.threads or 'default'}.\n\n")
        md.write("| h | wall s | c_min | t(c_min) | V_max | t(V_max) | y_c(3) | L2(V_c − MooNMD)/L2 |\n")
        md.write("|---|---|---|---|---|---|---|---|\n")
        for name in ("TP2D", "FreeLIFE", "MooNMD"):
            md.write(f"| {name} | | " + " | ".join(f"{REFERENCE[k][name]:.4f}" for k in keys) + " | |\n")
        for r in results:
            md.write(f"| {r['h']} | {r['wall_s']:.1f} | " +
                     " | ".join(f"{r[k]:.4f}" for k in keys) + f" | {r['v_l2_relative']:.2e} |\n")
        md.write("\nDeviation from MooNMD: " + "; ".join(
            f"h={r['h']}: Δc_min {r['c_min'] - 0.9013:+.4f}, ΔV_max "
            f"{100 * (r['v_max'] / 0.2417 - 1):+.2f}%, Δy_c(3) {100 * (r['y_c_3'] / 1.0817 - 1):+.2f}%"
            for r in results) + ". Targets: |Δc_min| < 0.002, |ΔV_max| < 1%, |Δy_c(3)| < 0.5%.\n")
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, axes = plt.subplots(1, 3, figsize=(13, 3.8))
        for key, ax, label in zip(("v", "c", "y"), axes, ("rise velocity V_c", "circularity", "centroid y_c")):
            ax.plot([s["t"] for s in series], [s[key] for s in series], "k-", lw=2, label="MooNMD")
            for r in results:
                ax.plot([p["t"] for p in r["rows"]], [p[key] for p in r["rows"]], label=f"h={r['h']}")
            ax.set_xlabel("t")
            ax.set_title(label)
        axes[0].legend()
        fig.tight_layout()
        fig.savefig(os.path.join(args.out, stem + ".png"), dpi=110)
    except ImportError:
        print("matplotlib missing: no plot", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
