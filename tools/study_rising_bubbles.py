#!/usr/bin/env python3
"""Rising-bubbles study (issue #17): configs/paper/rising_bubbles_2d.json per tracker and
resolution, its emitter's bubbles and how well each keeps its volume once released.

Usage: tools/study_rising_bubbles.py path/to/bubblesim [--trackers mlsls,levelset]
           [--resolutions 128] [--frames 6,12,18,24] [--threads 2] [--set /ptr=value ...]
           [--variant 'NAME:/ptr=value;/ptr=value' ...] [--label NAME] [--out docs/validation]

A resolution is the cells along x (y has 1.5 times as many). At each frame asked it reads
report.json: the bubbles released so far (the "emit" events), those that still exist, each
bubble's volume (with the regions split from it) against the volume it was released with, the
largest and smallest of those ratios, and the tank's volume against what it held minus what it
gave up to the bubbles. A run that fails is measured on the frames it wrote, and its failure is a
row of its own. Each --variant adds its --set edits to the runs under its name (the runs without
them are the variant "base"). Writes rising_bubbles_<label>.csv beside printing a table.
"""
import argparse
import os
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from study_common import (add_variant_study_arguments, family_volumes,  # noqa: E402
                          frame_rows_study, run_variant_study, write_study_table)

SCENE = os.path.join(os.path.dirname(HERE), "configs", "paper", "rising_bubbles_2d.json")
TANK = 1.2  # the scene's tank: [0, 1] x [0, 1.2]


def rows_of(report, frames, common):
    """One row per frame asked that the run wrote."""
    released, given, rows = {}, 0.0, []
    for entry in report["frames"]:
        for e in entry["events"]:
            if e["kind"] == "emit":
                released[e["regions"][0]] = e["volumes"][0]
                given += e["volumes"][1]
        if entry["frame"] not in frames:
            continue
        volumes = family_volumes([r for r in entry["regions"] if r["id"] != 0], report)
        ratios = [volumes.get(n, 0.0) / v - 1 for n, v in released.items()]
        present = sum(1 for n in released if volumes.get(n, 0.0) > 0)
        rows.append(dict(common, frame=entry["frame"], time_s=entry["time"],
                         released=len(released), present=present,
                         largest_bubble_gain_percent=f"{100 * max(ratios):+.2f}",
                         largest_bubble_loss_percent=f"{100 * min(ratios):+.2f}",
                         tank_drift_percent=f"{100 * (volumes['tank'] / (TANK - given) - 1):+.3f}",
                         waiting=entry["diagnostics"].get("emit_bubbles.emitters_waiting", 0)))
    return rows


study = frame_rows_study(SCENE, lambda r: f"[{r},{r * 3 // 2}]", rows_of)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    add_variant_study_arguments(parser, "6,12,18,24",
                                os.path.join(os.path.dirname(HERE), "docs", "validation"))
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as folder:
        rows = run_variant_study(args, study, folder)
    keys = ["variant", "tracker", "resolution", "frame", "time_s", "released", "present",
            "waiting", "largest_bubble_gain_percent", "largest_bubble_loss_percent",
            "tank_drift_percent", "wall_s", "status"]
    write_study_table(rows, keys, args, "rising_bubbles")
    return 0


if __name__ == "__main__":
    sys.exit(main())
