#!/usr/bin/python3
"""Bubble volume drift in the full-size extremes, over several seeds (issue #4).

    /usr/bin/python3 tools/study_extremes.py build/bubblesim [--trackers mlsls,levelset]
        [--seeds 1,2,3,4] [--variants ratio_1e4,radius_1.5,swirl_cfl_2,touching]
        [--label TEXT] [--out docs/validation] [--set POINTER=VALUE ...]

The scenes are those of tools/study_accuracy_speed.py's extremes case (the CI scenes of
tests/stability/test_extremes.py at 48², 12 frames): a bubble at density ratio 1e4 that splits,
a 1.5-cell bubble, a 3 m/s swirl at CFL 2, three touching bubbles. They are chaotic at this size:
any change to the tracker, or another reseeding draw (the scene's "seed"), moves a single run's
drift by tens of percent. So each configuration runs once per seed and the table gives the mean
and the largest drift (largest |V(12)/V(1) - 1| over the bubbles). Writes
<out>/extremes[_LABEL].csv and prints a markdown table (append it to docs with its label).
"""
import argparse
import json
import os
import statistics
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import study_accuracy_speed  # noqa: E402  (the extremes scenes and their error)
import study_common  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
VARIANTS = "ratio_1e4,radius_1.5,swirl_cfl_2,touching"


def drift(binary, tracker, variant, seed, max_seconds, overrides=()):
    run = {"case": "extremes", "tracker": tracker, "resolution": 48, "variant": variant}
    doc = study_accuracy_speed.extremes_scene(run)
    doc["method"]["tracker"] = tracker
    doc["domain"]["resolution"] = run["resolution"]
    doc["seed"] = seed
    with tempfile.TemporaryDirectory(prefix="bubblesim_extremes_") as tmp:
        path = os.path.join(tmp, "scene.json")
        with open(path, "w") as f:
            json.dump(doc, f)
        out = os.path.join(tmp, "out")
        failure, _ = study_common.timed_run(
            [binary, "run", path, "--out", out, "--backend", "cpu", "--threads", "1",
             *[a for o in overrides for a in ("--set", o)]], max_seconds)
        if failure:
            return None, failure
        with open(os.path.join(out, "report.json")) as f:
            return study_accuracy_speed.extremes_error(run, json.load(f))["error"], None


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("binary")
    parser.add_argument("--trackers", default="mlsls,levelset")
    parser.add_argument("--seeds", default="1,2,3,4")
    parser.add_argument("--variants", default=VARIANTS)
    parser.add_argument("--label", default="", help="what the binary is (a commit), for the table")
    parser.add_argument("--out", default=os.path.join(ROOT, "docs", "validation"))
    parser.add_argument("--max-seconds", type=float, default=600)
    parser.add_argument("--set", action="append", default=[], metavar="POINTER=VALUE",
                        help="a scene override for every run (repeatable), e.g. "
                             "/method/mlsls/volume_correction=true")
    args = parser.parse_args()
    seeds = [int(s) for s in args.seeds.split(",")]
    rows = []
    for tracker in args.trackers.split(","):
        for variant in args.variants.split(","):
            drifts = []
            for seed in seeds:
                value, failure = drift(args.binary, tracker, variant, seed, args.max_seconds,
                                       args.set)
                if failure:
                    print(f"{tracker} {variant} seed {seed}: {failure}", file=sys.stderr)
                    continue
                drifts.append(value)
            rows.append((tracker, variant, drifts))
            if drifts:
                print(f"{tracker} {variant}: mean {statistics.mean(drifts):.3f} max "
                      f"{max(drifts):.3f} ({' '.join(f'{d:.3f}' for d in drifts)})", flush=True)
    os.makedirs(args.out, exist_ok=True)
    name = f"extremes_{args.label}.csv" if args.label else "extremes.csv"
    with open(os.path.join(args.out, name), "w") as f:
        f.write("label,tracker,variant,seed,drift\n")
        for tracker, variant, drifts in rows:
            for seed, value in zip(seeds, drifts):
                f.write(f"{args.label},{tracker},{variant},{seed},{value:.6g}\n")
    print(f"\n{args.label} — {study_common.machine_description()}, seeds {args.seeds}\n")
    print("| tracker | scene | mean drift | largest drift | per seed |")
    print("|---|---|---|---|---|")
    for tracker, variant, drifts in rows:
        if drifts:
            print(f"| {tracker} | {variant} | {statistics.mean(drifts):.1%} | {max(drifts):.1%} | "
                  f"{', '.join(f'{d:.2f}' for d in drifts)} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
