#!/usr/bin/python3
"""Static drop at La = 12000 (docs/references.md §4, Popinet 2009): spurious currents over tau.

    /usr/bin/python3 tools/study_static_bubble.py build/bubblesim [--trackers levelset,mlsls]
        [--resolution 32] [--threads 1] [--dimension 2|3] [--reuse DIR] [--set P=V ...]
        [--label NAME]

Runs configs/validation/static_bubble_{2d,3d}.json (D = 0.8, sigma = 1, rho = 1, mu from La,
to tau = t mu / D^2 = 1) per tracker; from every frame's velocity grid takes max|u| sqrt(D/sigma)
and from the report the drop's area (volume) change; writes
docs/validation/static_bubble_{2d,3d}.{csv,md}. With --reuse, reads DIR/<tracker>/report.json
of an earlier `bubblesim run` of the same scene instead of running (the 3D case takes an hour
with levelset on a 2-core machine). Target (issue #3): max|u| sqrt(D/sigma) <= 1e-6 at tau = 1
with D/dx = 25.6 (32 cells).
"""
import argparse
import json
import math
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import study_accuracy_speed  # noqa: E402  (max_speed from a frame's velocity grid)
import study_common  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DIAMETER, SIGMA, MU = 0.8, 1.0, 0.0081650


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("binary")
    parser.add_argument("--trackers", default="levelset,mlsls")
    parser.add_argument("--resolution", type=int, default=32)
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--max-seconds", type=float, default=1800)
    parser.add_argument("--dimension", type=int, choices=[2, 3], default=2)
    parser.add_argument("--reuse", help="folder of earlier runs, one subfolder per tracker")
    parser.add_argument("--set", action="append", default=[], help="extra --set for every run")
    parser.add_argument("--label", help="output file names; default static_bubble_<D>d")
    args = parser.parse_args()
    name = f"static_bubble_{args.dimension}d"
    scene = os.path.join(ROOT, "configs", "validation", name + ".json")
    area0 = (math.pi * (DIAMETER / 2) ** 2 if args.dimension == 2
             else 4 / 3 * math.pi * (DIAMETER / 2) ** 3)
    rows, summary = [], []
    for tracker in args.trackers.split(","):
        with tempfile.TemporaryDirectory() as out:
            if args.reuse:
                out = os.path.join(args.reuse, tracker)
                with open(os.path.join(out, "report.json")) as f:
                    wall = sum(frame["wall_s"] for frame in json.load(f)["frames"])
            else:
                command = [args.binary, "run", scene, "--out", out, "--backend", "cpu",
                           "--threads", str(args.threads), "--set", f"/method/tracker={tracker}",
                           "--set", f"/domain/resolution={args.resolution}"]
                for s in args.set:
                    command += ["--set", s]
                failure, wall = study_common.timed_run(command, args.max_seconds)
                if failure:
                    summary.append((tracker, failure))
                    continue
            with open(os.path.join(out, "report.json")) as f:
                report = json.load(f)
            for frame in report["frames"]:
                drop = next(r for r in frame["regions"] if r["name"] == "drop")
                rows.append((tracker, frame["time"], frame["time"] * MU / DIAMETER ** 2,
                             study_accuracy_speed.max_speed(frame["file"]) *
                             math.sqrt(DIAMETER / SIGMA), drop["volume"] / area0 - 1))
            last = rows[-1]
            summary.append((tracker, f"{last[3]:.2e}", f"{max(abs(r[4]) for r in rows if r[0] == tracker):.1e}",
                            f"{wall:.0f}"))
            print(tracker, summary[-1], flush=True)
    folder = os.path.join(ROOT, "docs", "validation")
    name = args.label or name
    with open(os.path.join(folder, name + ".csv"), "w") as f:
        f.write("tracker,t,tau,max_u_scaled,area_change\n")
        for r in rows:
            f.write(f"{r[0]},{r[1]:.4f},{r[2]:.4f},{r[3]:.4e},{r[4]:.4e}\n")
    with open(os.path.join(folder, name + ".md"), "w") as f:
        f.write(f"# Static drop, La = 12000, {args.dimension}D (docs/references.md §4)\n\n")
        f.write(f"Produced by `tools/study_static_bubble.py {' '.join(sys.argv[1:])}` on "
                f"{study_common.machine_description()}; D/dx = {0.8 * args.resolution:g}, "
                f"to tau = 1. Series: {name}.csv.\n\n")
        measure = "A" if args.dimension == 2 else "V"
        f.write(f"| tracker | max\\|u\\| sqrt(D/σ) at τ = 1 | max \\|Δ{measure}\\|/{measure} | wall s |\n")
        f.write("|---|---|---|---|\n")
        for s in summary:
            f.write("| " + " | ".join(s) + (" | | |" if len(s) == 2 else " |") + "\n")
        f.write("\nTarget (issue #3): max|u| sqrt(D/σ) ≤ 1e-6 at τ = 1.\n")


if __name__ == "__main__":
    main()
