#!/usr/bin/python3
"""The speed/accuracy trade of bubblesim, measured (issue #5).

    /usr/bin/python3 tools/study_accuracy_speed.py build/bubblesim [--cases vortex,static,hysing,
        smallest] [--threads 1] [--max-seconds 900] [--quick] [--fresh]

Runs each validation case over its knobs (tracker, resolution, velocity advection, pressure
tolerance, MLSLS particles per cell, CFL): the resolution sweep per tracker, then one knob at a
time around the base configuration. Every run's error against the reference (docs/references.md) or
the exact solution, wall time, peak host memory, device memory and particle count go to
docs/accuracy-speed/runs.csv; error-against-time plots with the Pareto front marked go to
docs/accuracy-speed/<case>.png; the tables between the study markers of docs/accuracy-speed.md
are rewritten (the text around them is kept). Finished runs are cached in
docs/accuracy-speed/runs.json, so a second call only redoes what is missing (--fresh: all).

Cases (all 2D, CPU backend):
  vortex    vortex in a box, T = 2 (docs/references.md §2): L1 shape error at t = T, area change.
  static    static drop, La = 12000 (docs/references.md §4), to t = 2 s (tau = 0.026): spurious
            currents max|u| sqrt(D/sigma) from the velocity grid, volume change.
  hysing    Hysing et al. 2009 case 1 to t = 3 (docs/references.md §1): relative L2 distance of the
            rise velocity from the MooNMD series; c_min, V_max, y_c(3) against the table.
  smallest  static drop of radius 1.5 ... 6 cells, off the grid's symmetry, for 1000 substeps:
            volume drift, with and without volume control.
  extremes  the scenes of tests/stability/test_extremes.py at full size (48², 12 frames):
            largest bubble volume drift.
Needs /usr/bin/python3 with numpy, matplotlib and pyopenvdb (Debian python3-openvdb).
"""
import argparse
import csv
import json
import math
import os
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import study_hysing  # noqa: E402  (reference table, MooNMD series, bubble figures)
import study_common  # noqa: E402

try:
    import pyopenvdb as vdb
except ImportError:
    print("study_accuracy_speed: needs pyopenvdb (Debian python3-openvdb)", file=sys.stderr)
    raise

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CONFIGS = os.path.join(ROOT, "configs", "validation")
DOC = os.path.join(ROOT, "docs", "accuracy-speed.md")
DATA = os.path.join(ROOT, "docs", "accuracy-speed")
BEGIN, END = "<!-- study:begin -->", "<!-- study:end -->"

KNOBS = ["tracker", "resolution", "advection", "tolerance", "particles_per_cell", "cfl",
         "volume_control", "radius_cells", "quality", "variant"]
POINTERS = {"tracker": "/method/tracker", "resolution": "/domain/resolution",
            "advection": "/method/advection", "tolerance": "/method/pressure/tolerance",
            "particles_per_cell": "/method/mlsls/particles_per_cell", "cfl": "/time/cfl",
            "volume_control": "/method/volume_control", "quality": "/quality"}
TRACKERS = ("levelset", "mlsls")
# Keys a quality preset may fill (core/scene/quality_preset.cpp): a preset run removes them from
# the case's scene so that the preset, not the file, decides.
PRESET_KNOBS = {"advection": ("method", "advection"),
                "tolerance": ("method", "pressure", "tolerance"),
                "particles_per_cell": ("method", "mlsls", "particles_per_cell"),
                "cfl": ("time", "cfl")}

# --- the sweeps -----------------------------------------------------------------------------


def sweep(base, resolutions, one_at_a_time):
    """The resolution sweep per tracker, then each knob of `one_at_a_time` changed alone."""
    runs = []
    for tracker in TRACKERS:
        for n in resolutions:
            runs.append({**base, "tracker": tracker, "resolution": n})
    for knob, values, trackers in one_at_a_time:
        for tracker in trackers:
            for v in values:
                if knob == "quality":  # the preset, not the base, picks the keys it covers
                    runs.append({**{k: x for k, x in base.items() if k not in PRESET_KNOBS},
                                 "tracker": tracker, "quality": v})
                else:
                    runs.append({**base, "tracker": tracker, knob: v})
    unique, seen = [], set()
    for r in runs:
        key = run_key(r)
        if key not in seen:
            seen.add(key)
            unique.append(r)
    return unique


# The base configuration of each case: the one-knob-at-a-time sweeps change one key of it.
BASES = {
    "vortex": {"case": "vortex", "tracker": "levelset", "resolution": 64, "cfl": 1.0},
    "static": {"case": "static", "tracker": "levelset", "resolution": 32,
               "advection": "maccormack", "tolerance": 1e-8},
    "hysing": {"case": "hysing", "tracker": "levelset", "resolution": 40,
               "advection": "maccormack", "tolerance": 1e-6, "cfl": 0.5},
    "smallest": {"case": "smallest", "tracker": "levelset", "resolution": 32},
    "extremes": {"case": "extremes", "tracker": "levelset", "resolution": 48},
}


def plan(case, quick):
    base = BASES[case]
    if case == "vortex":
        return sweep(base, [32, 64] if quick else [32, 64, 128],
                     [] if quick else [("cfl", [0.25, 0.5, 2.0], TRACKERS),
                                       ("particles_per_cell", [4, 16], ["mlsls"]),
                                       ("quality", ["preview"], TRACKERS)])
    if case == "static":
        return sweep(base, [16, 32] if quick else [16, 32, 64],
                     [] if quick else [("advection", ["semi_lagrangian"], TRACKERS),
                                       ("tolerance", [1e-3, 1e-4, 1e-6], TRACKERS),
                                       ("particles_per_cell", [4], ["mlsls"])])
    if case == "hysing":
        return sweep(base, [20] if quick else [20, 40, 80],
                     [] if quick else [("advection", ["semi_lagrangian"], TRACKERS),
                                       ("tolerance", [1e-3, 1e-4, 1e-8], TRACKERS),
                                       ("cfl", [0.25, 1.0, 2.0], TRACKERS),
                                       ("particles_per_cell", [4], ["mlsls"]),
                                       ("quality", ["preview", "validation"], TRACKERS)])
    if case == "smallest":
        radii = [2.0, 4.0] if quick else [1.5, 2.0, 3.0, 4.0, 6.0]
        runs = [{"case": "smallest", "tracker": t, "resolution": 32, "radius_cells": r,
                 "volume_control": vc}
                for t in TRACKERS for vc in (True, False) for r in radii]
        # The same radii in cells on a finer grid: is the threshold a matter of cells alone?
        runs += [{"case": "smallest", "tracker": t, "resolution": 64, "radius_cells": r,
                  "volume_control": True}
                 for t in TRACKERS for r in ([] if quick else [2.0, 3.0, 4.0])]
        return runs
    if case == "extremes":
        variants = ["ratio_1e4", "strong_tension", "radius_1.5", "swirl_cfl_2", "touching"]
        return [{"case": "extremes", "tracker": t, "resolution": 48, "variant": v}
                for v in (variants[:2] if quick else variants) for t in TRACKERS]
    raise ValueError(case)


def run_key(run):
    return json.dumps({k: run[k] for k in ["case"] + KNOBS if run.get(k) is not None},
                      sort_keys=True)


# --- running one configuration --------------------------------------------------------------


def report_of(out_dir):
    with open(os.path.join(out_dir, "report.json")) as f:
        return json.load(f)


def common_figures(report):
    frames = report["frames"]
    memory = [f.get("memory", {}) for f in frames]
    particles = [v for f in frames for k, v in f["diagnostics"].items()
                 if k == "particle_to_grid.particles"]
    stage_s = {}
    for f in frames:
        for k, v in f["stages"].items():
            stage_s[k] = stage_s.get(k, 0.0) + v
    return {"substeps": sum(f["substeps"] for f in frames),
            "host_peak_bytes": max((m.get("host_peak_bytes", 0) for m in memory), default=0),
            "device_peak_bytes": max((m.get("device_bytes", 0) for m in memory), default=0),
            "particles": int(max(particles)) if particles else 0,
            "dt_limits": sorted({f["dt_limit"] for f in frames}),
            "stage_s": stage_s}


def vortex_arguments(run):
    period, cells = 2.0, run["resolution"]
    frames = 4 * int(period)
    c = f"cos(pi*t/{period:g})"
    return ["--set", f"/velocity/prescribed/x=-sin(pi*x)^2 * sin(2*pi*y) * {c}",
            "--set", f"/velocity/prescribed/y=sin(pi*y)^2 * sin(2*pi*x) * {c}",
            "--set", f"/time/frames={frames}", "--set", f"/time/fps={frames / period!r}",
            "--set", f"/time/max_substeps={math.ceil(8 * cells / (frames / period)) + 8}",
            "--frames", f"{frames}-{frames}"]


def vortex_error(run, report):
    cells = run["resolution"]
    dx = 1.0 / cells
    grids, _ = vdb.readAll(report["frames"][-1]["file"])
    grid = next(g for g in grids if g.name == "disk")
    phi = np.zeros((cells, cells, 1), dtype=np.float32)
    grid.copyToArray(phi, ijk=(0, 0, 0))
    centres = (np.arange(cells) + 0.5) * dx
    x, y = np.meshgrid(centres, centres, indexing="ij")
    exact = np.hypot(x - 0.5, y - 0.75) - 0.15
    h = np.clip(0.5 - phi[:, :, 0].astype(np.float64) / dx, 0, 1)
    h0 = np.clip(0.5 - exact / dx, 0, 1)
    area0 = h0.sum() * dx * dx
    return {"error": np.abs(h - h0).sum() * dx * dx / (2 * math.pi * 0.15),
            "area_change": (h.sum() - h0.sum()) / h0.sum(), "area0": area0}


STATIC_END_S = 2.0  # tau = t mu / D^2 = 0.026 at La = 12000


def static_arguments(run):
    return ["--set", f"/time/fps={1.0 / STATIC_END_S!r}", "--set", "/time/frames=1",
            "--set", "/time/max_substeps=100000"]


def max_speed(path):
    grids, _ = vdb.readAll(path)
    grid = next(g for g in grids if g.name == "vel")
    speed = 0.0
    for value in grid.citerOnValues():
        v = value["value"]
        speed = max(speed, math.sqrt(sum(c * c for c in v)))
    return speed


def static_error(run, report):
    diameter, sigma = 0.8, 1.0
    frame = report["frames"][-1]
    drop = next(r for r in frame["regions"] if r["name"] == "drop")
    area0 = math.pi * 0.4 ** 2
    return {"error": max_speed(frame["file"]) * math.sqrt(diameter / sigma),
            "area_change": (drop["volume"] - area0) / area0}


def hysing_arguments(run):
    return ["--set", "/output/grids/surface=false", "--frames", "300-300"]


def hysing_error(run, report):
    figures = study_hysing.figures(study_hysing.bubble_series(report), study_hysing.load_series())
    ref = {k: v["MooNMD"] for k, v in study_hysing.REFERENCE.items()}
    return {"error": figures["v_l2_relative"],
            "c_min": figures["c_min"], "d_c_min": figures["c_min"] - ref["c_min"],
            "v_max": figures["v_max"], "d_v_max": figures["v_max"] / ref["v_max"] - 1,
            "y_c_3": figures["y_c_3"], "d_y_c_3": figures["y_c_3"] / ref["y_c_3"] - 1}


def capillary_dt(cells, density_sum=2.0, sigma=1.0):
    """The capillary limit the solver uses (core/sim/time_step_limits.cpp), k = 1."""
    dx = 1.0 / cells
    return math.sqrt(density_sum * dx ** 3 / (4 * math.pi * sigma))


SMALLEST_STEPS = 1000


def smallest_arguments(run):
    # One substep per frame (the frame slightly shorter than the capillary limit), so the
    # report's per-frame volumes are per step; only the last frame is written.
    fps = 1.001 / capillary_dt(run["resolution"])
    radius = run["radius_cells"] / run["resolution"]
    # Off the grid's symmetry (a drop centred on a node of the 32² grid stays exactly at rest).
    centre = [0.5 + 0.3 / run["resolution"], 0.5 + 0.1 / run["resolution"]]
    return ["--set", f"/time/fps={fps!r}", "--set", f"/time/frames={SMALLEST_STEPS}",
            "--set", f"/regions/0/shape/radius={radius!r}",
            "--set", f"/regions/0/shape/center={json.dumps(centre)}",
            "--frames", f"{SMALLEST_STEPS}-{SMALLEST_STEPS}"]


def smallest_error(run, report):
    volumes = [next(r for r in f["regions"] if r["name"] == "drop")["volume"]
               for f in report["frames"]]
    drift = max(abs(v / volumes[0] - 1) for v in volumes) if volumes and volumes[0] > 0 else 1.0
    return {"error": drift, "area_change": volumes[-1] / volumes[0] - 1 if volumes[0] else -1.0}


def extremes_scene(run):
    """The scenes of tests/stability/test_extremes.py at twice their size and four times their
    length (48² instead of 24², 12 frames instead of 3)."""
    sys.path.insert(0, os.path.join(ROOT, "tests", "stability"))
    import test_extremes as t
    dx = 1.0 / run["resolution"]
    swirl = {"initial": {"x": "-3*sin(pi*x)^2*sin(2*pi*y)", "y": "3*sin(pi*y)^2*sin(2*pi*x)"}}
    changes = {
        "ratio_1e4": {"phases/air/density": 0.1},
        "strong_tension": {"surface_tension": 50.0, "gravity": [0, 0]},
        "radius_1.5": {"regions": [t.circle("bubble", (0.5, 0.5), 1.5 * dx)]},
        "swirl_cfl_2": {"time/cfl": 2.0, "surface_tension": 0.0, "velocity": swirl},
        "touching": {"regions": [t.circle("left", (0.15, 0.5), 0.15),
                                 t.circle("right", (0.45, 0.5), 0.15),
                                 t.circle("floor", (0.75, 0.15), 0.15)]},
    }[run["variant"]]
    return t.scene(name=run["variant"].replace(".", "_"),
                   **{"time/frames": 12, "time/max_substeps": 2000}, **changes)


def extremes_error(run, report):
    """Largest volume drift of a non-ambient region between the first and the last frame (with
    the regions split from it)."""
    first = study_common.family_volumes(report["frames"][0]["regions"], report)
    last = study_common.family_volumes(report["frames"][-1]["regions"], report)
    drift = max(abs(last[n] / first[n] - 1) for n in first if n != "pool")
    return {"error": drift, "area_change": drift}


CASES = {
    "vortex": ("vortex_in_box.json", vortex_arguments, vortex_error,
               "L1 shape error / perimeter at t = T (T = 2)"),
    "static": ("static_bubble_2d.json", static_arguments, static_error,
               "max|u| sqrt(D/sigma) at t = 2 s"),
    "hysing": ("hysing_case1.json", hysing_arguments, hysing_error,
               "relative L2 distance of V_c(t) from MooNMD"),
    "smallest": ("static_bubble_2d.json", smallest_arguments, smallest_error,
                 "max |V(t)/V(1) - 1| over 1000 substeps"),
    "extremes": (extremes_scene, lambda run: ["--frames", "12-12"], extremes_error,
                 "largest bubble volume drift over 12 frames"),
}


def execute(binary, run, threads, max_seconds):
    scene, arguments, error, _ = CASES[run["case"]]
    with tempfile.TemporaryDirectory(prefix="bubblesim_study_") as out_dir:
        if callable(scene):
            scene_path = os.path.join(out_dir, "scene.json")
            with open(scene_path, "w") as f:
                json.dump(scene(run), f)
            out_dir = os.path.join(out_dir, "out")
        else:
            scene_path = os.path.join(CONFIGS, scene)
        if run.get("quality"):
            with open(scene_path) as f:
                doc = json.load(f)
            for path in PRESET_KNOBS.values():
                node = doc
                for key in path[:-1]:
                    node = node.get(key, {})
                node.pop(path[-1], None)
            scene_path = os.path.join(out_dir, "scene.json")
            with open(scene_path, "w") as f:
                json.dump(doc, f)
            out_dir = os.path.join(out_dir, "out")
        command = [binary, "run", scene_path, "--out", out_dir,
                   "--backend", "cpu", "--threads", str(threads)]
        for knob, pointer in POINTERS.items():
            if run.get(knob) is not None:
                value = run[knob]
                value = str(value).lower() if isinstance(value, bool) else value
                command += ["--set", f"{pointer}={value}"]
        command += arguments(run)
        failure, wall = study_common.timed_run(command, max_seconds)
        if failure:
            return {"status": failure}
        report = report_of(out_dir)
        return {"status": "ok", "wall_s": wall, **common_figures(report), **error(run, report)}


# --- analysis and output --------------------------------------------------------------------


def pareto(rows):
    """Rows no other row beats in both error and time."""
    front = []
    for r in rows:
        if not any(o is not r and o["error"] <= r["error"] and o["wall_s"] <= r["wall_s"] and
                   (o["error"] < r["error"] or o["wall_s"] < r["wall_s"]) for o in rows):
            front.append(r)
    return front


def label(run):
    parts = [run["tracker"], f"{run['resolution']}²"]
    for knob in ("advection", "tolerance", "particles_per_cell", "cfl"):
        if knob in run and run[knob] != BASES[run["case"]].get(knob):
            short = {"advection": "", "tolerance": "tol ", "particles_per_cell": "ppc ",
                     "cfl": "cfl "}[knob]
            value = run[knob]
            parts.append(f"{short}{value:g}" if isinstance(value, float) else f"{short}{value}")
    if run.get("quality"):
        parts.append(f"quality {run['quality']}")
    if run.get("variant"):
        parts.append(run["variant"])
    if run["case"] == "smallest":
        parts.append(f"r = {run['radius_cells']:g} cells")
        parts.append("vc on" if run["volume_control"] else "vc off")
    return ", ".join(parts)


def order(rows, tracker):
    """Observed order from the resolution sweep at the base knobs (least squares in log-log)."""
    base = BASES[rows[0]["case"]] if rows else {}
    pts = [(r["resolution"], r["error"]) for r in rows
           if r["tracker"] == tracker and r["status"] == "ok" and r["error"] > 0 and
           all(r.get(k) == base.get(k) for k in KNOBS if k not in ("tracker", "resolution"))]
    if len(pts) < 2:
        return None
    x = np.log([p[0] for p in pts])
    y = np.log([p[1] for p in pts])
    return -float(np.polyfit(x, y, 1)[0])


def plot(case, rows, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    ok = [r for r in rows if r["status"] == "ok" and r["error"] > 0]
    if not ok:
        return False
    front = pareto(ok)
    fig, ax = plt.subplots(figsize=(7.5, 5))
    for tracker, marker in (("levelset", "o"), ("mlsls", "s")):
        pts = [r for r in ok if r["tracker"] == tracker]
        ax.scatter([r["wall_s"] for r in pts], [r["error"] for r in pts], marker=marker,
                   facecolors="none", edgecolors="C0" if tracker == "levelset" else "C1",
                   label=tracker)
    front.sort(key=lambda r: r["wall_s"])
    ax.plot([r["wall_s"] for r in front], [r["error"] for r in front], "k--", lw=1,
            label="Pareto front")
    for r in front:
        ax.annotate(label(r), (r["wall_s"], r["error"]), fontsize=7, xytext=(4, 3),
                    textcoords="offset points")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("wall time (s)")
    ax.set_ylabel(CASES[case][3])
    ax.set_title(f"{case}: error against time (one point per configuration)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return True


def fmt(value, spec=".3g"):
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "–"
    return format(value, spec)


def case_table(case, rows):
    front = {run_key(r) for r in pareto([r for r in rows if r["status"] == "ok"])}
    extra = {"vortex": [("area change", "area_change", "+.2%")],
             "static": [("area change", "area_change", "+.2e")],
             "hysing": [("c_min", "c_min", ".4f"), ("Δc_min", "d_c_min", "+.4f"),
                        ("ΔV_max", "d_v_max", "+.2%"), ("Δy_c(3)", "d_y_c_3", "+.2%")],
             "smallest": [("V(end)/V(1) − 1", "area_change", "+.2e")],
             "extremes": []}[case]
    head = (["configuration", "error"] + [e[0] for e in extra] +
            ["wall s", "substeps", "peak host MB", "particles", "dt limits", "front"])
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        if r["status"] != "ok":
            lines.append(f"| {label(r)} | {r['status']} |" + " |" * (len(head) - 2))
            continue
        cells = [label(r), fmt(r["error"])] + [fmt(r.get(k), s) for _, k, s in extra]
        cells += [fmt(r["wall_s"], ".1f"), str(r["substeps"]),
                  fmt(r["host_peak_bytes"] / 2 ** 20, ".0f"), str(r["particles"] or "–"),
                  " ".join(r["dt_limits"]), "●" if run_key(r) in front else ""]
        lines.append("| " + " | ".join(cells) + " |")
    return lines


def stage_table(rows):
    """ms per substep of every stage at the base configuration of each case and tracker."""
    lines = ["| case, tracker | " + " | ".join(
        ["advect_interfaces", "particle_to_grid", "grid_to_particle", "redistance",
         "interface_curvature", "advect_velocity", "viscosity", "projection",
         "prescribed_velocity"]) + " |", "|" + "---|" * 10]
    for case in ("vortex", "static", "hysing"):
        for tracker in TRACKERS:
            base = {**BASES[case], "tracker": tracker}
            r = next((r for r in rows if run_key(r) == run_key(base) and r["status"] == "ok"),
                     None)
            if not r:
                continue
            cells = [f"{case}, {tracker}"]
            for stage in lines[0].split(" | ")[1:]:
                stage = stage.strip(" |")
                s = r["stage_s"].get(stage)
                cells.append(fmt(1e3 * s / r["substeps"], ".3f") if s is not None else "not run")
            lines.append("| " + " | ".join(cells) + " |")
    return lines


def write_outputs(results, args, context):
    os.makedirs(DATA, exist_ok=True)
    columns = (["case"] + KNOBS + ["status", "error", "area_change", "c_min", "d_c_min",
                                   "d_v_max", "d_y_c_3", "wall_s", "substeps", "host_peak_bytes",
                                   "device_peak_bytes", "particles", "dt_limits"])
    with open(os.path.join(DATA, "runs.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(columns)
        for r in results:
            w.writerow([" ".join(r[c]) if c == "dt_limits" and c in r else r.get(c, "")
                        for c in columns])
    out = [BEGIN, "",
           f"Tables written by `{context['command']}` (rows cached in runs.json from earlier "
           f"calls keep their own figures) on {context['machine']}, "
           f"{context['date']}; runs single-threaded (`--threads {args.threads}`), CPU backend; "
           f"load average {context['load']} (other work shared the machine: wall times are "
           "comparable within this table, not absolute). Data: "
           "[accuracy-speed/runs.csv](accuracy-speed/runs.csv).", ""]
    for case in BASES:
        rows = [r for r in results if r["case"] == case]
        if not rows:
            continue
        out += [f"### {case}: {CASES[case][3]}", ""]
        if case not in ("smallest", "extremes"):
            orders = {t: order(rows, t) for t in TRACKERS}
            out.append("Observed order of the error over the resolution sweep: " + ", ".join(
                f"{t} {fmt(o, '.2f')}" for t, o in orders.items()) + ".")
            out.append("")
        out += case_table(case, rows) + [""]
        if case not in ("smallest", "extremes") and plot(case, rows, os.path.join(DATA, f"{case}.png")):
            out += [f"![{case}: error against wall time](accuracy-speed/{case}.png)", ""]
    out += ["### Cost of each stage (ms per substep, base configurations)", ""]
    out += stage_table(results) + ["", END]
    text = open(DOC).read() if os.path.exists(DOC) else f"# Accuracy and speed\n\n{BEGIN}\n{END}\n"
    head, rest = text.split(BEGIN, 1)
    tail = rest.split(END, 1)[1]
    with open(DOC, "w") as f:
        f.write(head + "\n".join(out) + tail)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("binary")
    parser.add_argument("--cases", default=",".join(BASES))
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--max-seconds", type=float, default=900.0)
    parser.add_argument("--quick", action="store_true", help="a few runs per case (minutes)")
    parser.add_argument("--fresh", action="store_true", help="ignore the cached runs")
    args = parser.parse_args()
    cache_path = os.path.join(DATA, "runs.json")
    cache = {}
    if os.path.exists(cache_path) and not args.fresh:
        with open(cache_path) as f:
            cache = {run_key(r): r for r in json.load(f)}
    os.makedirs(DATA, exist_ok=True)
    loads = [os.getloadavg()[0]]
    for case in args.cases.split(","):
        for run in plan(case, args.quick):
            key = run_key(run)
            if key in cache and cache[key]["status"] == "ok":
                continue
            print(f"{case}: {label(run)} ...", end=" ", flush=True)
            result = {**run, **execute(args.binary, run, args.threads, args.max_seconds)}
            print(result["status"], fmt(result.get("error")), fmt(result.get("wall_s"), ".1f"),
                  "s", flush=True)
            cache[key] = result
            with open(cache_path, "w") as f:
                json.dump(list(cache.values()), f, indent=1)
            loads.append(os.getloadavg()[0])
    results = [cache[run_key(r)] for case in BASES for r in plan(case, False)
               if run_key(r) in cache]
    context = {"command": "tools/study_accuracy_speed.py " + " ".join(sys.argv[1:]),
               "machine": study_common.machine_description(), "date": time.strftime("%Y-%m-%d"),
               "load": f"{min(loads):.1f}–{max(loads):.1f}"}
    write_outputs(results, args, context)
    print(f"wrote {DOC} and {DATA}/")


if __name__ == "__main__":
    main()
