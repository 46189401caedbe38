#!/usr/bin/env python3
"""Plateau study (issue #17): the paper's dry four-bubble cluster, its junction angles and its
bubbles' volumes over time, per tracker.

Usage: tools/study_plateau.py path/to/bubblesim [--trackers mlsls,levelset]
           [--resolutions 128] [--frames 6,12,24] [--threads 2] [--set /ptr=value ...]
           [--variant 'NAME:/ptr=value;/ptr=value' ...] [--label NAME] [--out docs/validation]

For each tracker and resolution it runs configs/paper/four_bubbles_2d.json and, at each frame
asked, measures the angles at the junctions of three bubbles with tools/plateau_angles.py (their
largest deviation from 120 degrees) and each bubble's volume, with the regions split from it,
against its first frame's (from report.json). A run that fails is measured on the frames it
wrote, and its failure is a row of its own. Each --variant adds its --set edits to the runs under its name (the runs without
them are the variant "base"). Writes plateau_<label>.csv beside printing a table.
"""
import argparse
import json
import os
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import plateau_angles  # noqa: E402
from study_common import (add_variant_study_arguments, family_volumes,  # noqa: E402
                          run_study_scene, run_variant_study, write_study_table)

SCENE = os.path.join(os.path.dirname(HERE), "configs", "paper", "four_bubbles_2d.json")


def study(binary, tracker, resolution, frames, threads, sets, folder, variant="base"):
    out = os.path.join(folder, f"{variant}_{tracker}_{resolution}")
    failure, wall, report = run_study_scene(binary, SCENE, out, tracker,
                                            f"[{resolution},{resolution}]", max(frames), threads,
                                            sets)
    rows = []
    try:
        with open(os.path.join(out, "scene.resolved.json")) as f:  # a variant may set it
            resolution = json.load(f)["domain"]["resolution"][0]
    except (OSError, ValueError, KeyError):
        report = {"frames": []}
    written = {f["frame"]: f for f in report["frames"]}
    def bubbles(entry):  # each bubble with the regions split from it; the ambient left out
        return family_volumes([r for r in entry["regions"] if r["id"] != 0], report)
    first = bubbles(report["frames"][0]) if written else {}
    for frame in (f for f in frames if f in written):  # a failed run: the frames before it
        entry = written[frame]
        volumes = bubbles(entry)
        drift = max(abs(volumes.get(n, 0.0) / v - 1) for n, v in first.items())
        junctions = plateau_angles.measure(os.path.join(out, f"four_bubbles.{frame:04d}.vdb"))
        angles = [a for j in junctions if j["angles_degrees"] for a in j["angles_degrees"]]
        fitted = sum(1 for j in junctions if j["angles_degrees"])
        rows.append({
            "variant": variant, "tracker": tracker, "resolution": resolution, "frame": frame,
            "time_s": entry["time"], "junctions": len(junctions), "fitted": fitted,
            "largest_angle_deviation_percent": (
                round(100 * max(abs(a / 120 - 1) for a in angles), 2) if angles else ""),
            "angles_degrees": " ".join(f"{a:.1f}" for a in angles),
            "largest_volume_drift_percent": round(100 * drift, 3),
            "wall_s": round(wall, 1), "status": "ok"})
    if failure:
        rows.append({"variant": variant, "tracker": tracker, "resolution": resolution,
                     "frame": "", "wall_s": round(wall, 1), "status": failure})
    return rows


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    add_variant_study_arguments(parser, "6,12,24",
                                os.path.join(os.path.dirname(HERE), "docs", "validation"))
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as folder:
        rows = run_variant_study(args, study, folder)
    keys = ["variant", "tracker", "resolution", "frame", "time_s", "junctions", "fitted",
            "largest_angle_deviation_percent", "angles_degrees", "largest_volume_drift_percent",
            "wall_s", "status"]
    # A broken cluster has dozens of junctions: the table cuts them, the CSV keeps every angle.
    write_study_table(rows, keys, args, "plateau", cell_width=60)
    return 0


if __name__ == "__main__":
    sys.exit(main())
