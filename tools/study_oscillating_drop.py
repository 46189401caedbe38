#!/usr/bin/python3
"""Oscillating drop (issue #18): frequency and damping of the n = 2 capillary mode against the
linear viscous theory (tools/capillary_theory.py), per tracker and resolution.

    /usr/bin/python3 tools/study_oscillating_drop.py build/bubblesim [--dimension 2|3]
        [--trackers mlsls,levelset] [--diameters 16,32,64] [--frames N] [--threads 2]
        [--set POINTER=VALUE ...] [--out docs/validation] [--label NAME]

Runs configs/validation/oscillating_drop_{2d,3d}.json with D/dx cells across the drop; from every
written frame takes the drop's zero level set (the crossings of its region grid between voxel
centres) and fits r = r0 + (translation) + a P(theta) by least squares, P = cos n theta (2D) or
P_n(cos theta) (3D), theta from the mode axis. a(t) is then fitted with
A exp(-gamma t) cos(omega t + phase) + c over the frames where the theory's envelope is above 5%
of a(0). Writes <out>/<label>.csv (one row per run), <label>_series.csv (a(t) of every run) and
<label>.png (a(t)/R beside the theory). Targets: omega within 1% and gamma within 10% at
D/dx >= 32; the amplitude of the last period below 1e-3 R (no spurious rest shape).
"""
import argparse
import csv
import json
import math
import os
import sys
import tempfile

import numpy as np
import pyopenvdb as vdb
from scipy.optimize import curve_fit

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import capillary_theory  # noqa: E402
import study_common  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def crossings(grid):
    """World positions of the zero crossings of a level-set grid along every axis between
    neighbouring voxel centres of its narrow band (linear interpolation)."""
    lo, hi = (np.array(c) for c in grid.evalActiveVoxelBoundingBox())
    lo, hi = lo - 1, hi + 1
    values = np.full(tuple(hi - lo + 1), grid.background, dtype=np.float32)
    grid.copyToArray(values, ijk=tuple(int(v) for v in lo))
    phi = values.astype(np.float64)
    points = []
    for axis in range(3):
        if phi.shape[axis] < 2:
            continue
        a = np.take(phi, range(phi.shape[axis] - 1), axis=axis)
        b = np.take(phi, range(1, phi.shape[axis]), axis=axis)
        # Both ends inside the narrow band: off it the grid holds the background value with
        # either sign (inactive voxels inside the drop need not carry -background).
        band = (np.abs(a) < 0.999 * grid.background) & (np.abs(b) < 0.999 * grid.background)
        where = np.nonzero(((a < 0) != (b < 0)) & band)
        t = a[where] / (a[where] - b[where])
        ijk = np.stack(where, axis=1).astype(np.float64)
        ijk[:, axis] += t
        points.append(ijk + lo)
    ijk = np.concatenate(points)
    origin = np.array(grid.transform.indexToWorld((0, 0, 0)))
    step = np.array(grid.transform.indexToWorld((1, 1, 1))) - origin
    return origin + ijk * step


def mode_amplitude(points, center, axis, n, dimension):
    """(r0, a): least-squares radius and mode amplitude of the points about `center`."""
    d = points[:, :dimension] - center[:dimension]
    r = np.linalg.norm(d, axis=1)
    unit = d / r[:, None]
    cos_t = unit @ axis[:dimension]
    if dimension == 2:
        sin_t = unit[:, 1] * axis[0] - unit[:, 0] * axis[1]
        mode = np.cos(n * np.arctan2(sin_t, cos_t))
    else:
        mode = np.polynomial.legendre.legval(cos_t, [0] * n + [1])
    basis = np.column_stack([np.ones_like(r), unit, mode])  # unit: translation, first order
    coef, *_ = np.linalg.lstsq(basis, r, rcond=None)
    return coef[0], coef[-1]


def damped_cosine(t, amplitude, gamma, omega, phase, offset):
    return amplitude * np.exp(-gamma * t) * np.cos(omega * t + phase) + offset


def fit_series(times, amps, omega, gamma, a0):
    """(omega, gamma, offset) of a damped cosine through a(t), from the theory's guess."""
    keep = np.exp(-gamma * times) > 0.05
    p0 = [a0, gamma, omega, 0.0, 0.0]
    popt, _ = curve_fit(damped_cosine, times[keep], amps[keep], p0=p0, maxfev=20000)
    return popt[2], popt[1], popt[4]


def scene_parameters(scene):
    drop = scene["regions"][0]
    liquid = scene["phases"][drop["phase"]]
    ambient = scene["phases"][scene["ambient"]["phase"]]
    shape = drop["shape"]
    axis = np.array(shape["mode"].get("axis", [1, 0, 0][:scene["dimension"]]), dtype=float)
    axis = np.concatenate([axis / np.linalg.norm(axis), np.zeros(3 - len(axis))])
    return dict(name=drop["name"], radius=shape["radius"], n=shape["mode"]["n"],
                amplitude=shape["mode"]["amplitude"], center=np.array(shape["center"] + [0.0] *
                                                                      (3 - len(shape["center"]))),
                axis=axis, sigma=scene["surface_tension"],
                rho=(liquid["density"], ambient["density"]),
                mu=(liquid.get("viscosity", 0.0), ambient.get("viscosity", 0.0)), fps=scene["time"]["fps"])


def measure_run(folder, dimension):
    """(times, mode amplitudes, wall seconds, parameters) of a run's folder; the parameters are
    those of the scene it ran (scene.resolved.json: --set edits included), and the amplitude at
    t = 0 the scene's."""
    with open(os.path.join(folder, "report.json")) as f:
        report = json.load(f)
    with open(os.path.join(folder, "scene.resolved.json")) as f:
        resolved = json.load(f)
    prefix = resolved["output"]["prefix"]
    p = scene_parameters(resolved)
    times, amps = [0.0], [p["amplitude"] * p["radius"]]
    for frame in report["frames"]:
        path = os.path.join(folder, f"{prefix}.{frame['frame']:04d}.vdb")
        grid = vdb.read(path, p["name"])
        _, a = mode_amplitude(crossings(grid), p["center"], p["axis"], p["n"], dimension)
        times.append(frame["time"])
        amps.append(a)
    wall = sum(frame["wall_s"] for frame in report["frames"])
    return np.array(times), np.array(amps), wall, p


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("binary")
    parser.add_argument("--dimension", type=int, choices=[2, 3], default=2)
    parser.add_argument("--trackers", default="mlsls,levelset")
    parser.add_argument("--diameters", default="16,32,64", help="cells across the drop")
    parser.add_argument("--frames", type=int, help="override /time/frames")
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--set", action="append", default=[], help="extra --set for every run")
    parser.add_argument("--max-seconds", type=float, default=7200)
    parser.add_argument("--out", default=os.path.join(ROOT, "docs", "validation"))
    parser.add_argument("--label", help="file names; default oscillating_drop_<D>d")
    parser.add_argument("--keep", help="keep the runs' folders under this folder")
    args = parser.parse_args()
    name = f"oscillating_drop_{args.dimension}d"
    label = args.label or name
    scene_file = os.path.join(ROOT, "configs", "validation", name + ".json")
    with open(scene_file) as f:
        scene = json.load(f)
    p = scene_parameters(scene)
    omega0, omega_th, gamma_th = capillary_theory.damped_mode(
        args.dimension, p["n"], p["radius"], p["sigma"], p["rho"], p["mu"])
    print(f"theory: omega0 {omega0:.5g} (inviscid), omega {omega_th:.5g}, gamma {gamma_th:.5g}")
    machine = study_common.machine_description()
    rows, series = [], {}
    for tracker in args.trackers.split(","):
        for cells in (int(c) for c in args.diameters.split(",")):
            resolution = round(cells * scene["domain"]["size"][0] / (2 * p["radius"]))
            with tempfile.TemporaryDirectory() as tmp:
                out = os.path.join(args.keep, f"{tracker}_{cells}") if args.keep else tmp
                command = [args.binary, "run", scene_file, "--out", out, "--force",
                           "--threads", str(args.threads), "--set", f"/method/tracker={tracker}",
                           "--set", f"/domain/resolution={resolution}"]
                if args.frames:
                    command += ["--set", f"/time/frames={args.frames}"]
                for s in args.set:
                    command += ["--set", s]
                failure, _ = study_common.timed_run(command, args.max_seconds)
                if failure:
                    print(f"{tracker} D/dx={cells}: {failure}")
                    rows.append(dict(tracker=tracker, cells_per_diameter=cells, status=failure))
                    continue
                times, amps, wall, p = measure_run(out, args.dimension)
            omega0, omega_th, gamma_th = capillary_theory.damped_mode(
                args.dimension, p["n"], p["radius"], p["sigma"], p["rho"], p["mu"])
            omega, gamma, offset = fit_series(times, amps, omega_th, gamma_th, amps[0])
            period = 2 * math.pi / omega_th
            last = np.abs(amps[times >= times[-1] - period]).max() / p["radius"]
            row = dict(tracker=tracker, cells_per_diameter=cells, resolution=resolution,
                       omega_theory=omega_th, gamma_theory=gamma_th,
                       omega=omega, omega_error=omega / omega_th - 1, gamma=gamma,
                       gamma_error=gamma / gamma_th - 1, offset_over_R=offset / p["radius"],
                       last_period_amplitude_over_R=last, t_end=times[-1], wall_s=wall,
                       status="ok", machine=machine)
            rows.append(row)
            series[(tracker, cells)] = (times, amps)
            print(f"{tracker:8s} D/dx={cells:3d}: omega {omega:.5g} ({row['omega_error']:+.2%}), "
                  f"gamma {gamma:.4g} ({row['gamma_error']:+.1%}), last period "
                  f"{last:.2e} R, offset {row['offset_over_R']:+.1e} R, {wall:.0f} s")
    write_outputs(args, label, rows, series, p, omega_th, gamma_th, omega0)


def write_outputs(args, label, rows, series, p, omega_th, gamma_th, omega0):
    os.makedirs(args.out, exist_ok=True)
    keys = ["tracker", "cells_per_diameter", "resolution", "omega_theory", "gamma_theory",
            "omega", "omega_error", "gamma",
            "gamma_error", "offset_over_R", "last_period_amplitude_over_R", "t_end", "wall_s",
            "status", "machine"]
    with open(os.path.join(args.out, label + ".csv"), "w", newline="") as f:
        f.write(f"# theory: omega0 {omega0:.6g}, omega {omega_th:.6g}, gamma {gamma_th:.6g}"
                f" (tools/capillary_theory.py)\n")
        w = csv.DictWriter(f, fieldnames=keys, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})
    with open(os.path.join(args.out, label + "_series.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["tracker", "cells_per_diameter", "time", "amplitude_over_R"])
        for (tracker, cells), (times, amps) in series.items():
            for t, a in zip(times, amps):
                w.writerow([tracker, cells, f"{t:.6g}", f"{a / p['radius']:.6g}"])
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return
    fig, ax = plt.subplots(figsize=(8, 4.5))
    t_end = max((s[0][-1] for s in series.values()), default=1.0)
    t = np.linspace(0, t_end, 2000)
    ax.plot(t, p["amplitude"] * np.exp(-gamma_th * t) * np.cos(omega_th * t), "k-", lw=2.5,
            alpha=0.35, label="linear viscous theory")
    for (tracker, cells), (times, amps) in series.items():
        ax.plot(times, amps / p["radius"], ".-" if tracker == "mlsls" else "x--", ms=3, lw=0.8,
                label=f"{tracker}, D/dx = {cells}")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("mode amplitude a / R")
    ax.set_title(f"{args.dimension}D oscillating drop, n = {p['n']}")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, label + ".png"), dpi=110)


if __name__ == "__main__":
    main()
