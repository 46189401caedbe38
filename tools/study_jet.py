#!/usr/bin/env python3
"""Liquid-source study (issue #17): configs/validation/jet_2d.json per tracker and resolution,
the liquid in the box against what the source poured in.

Usage: tools/study_jet.py path/to/bubblesim [--trackers mlsls,levelset] [--resolutions 48]
           [--frames 2,4,6,8] [--threads 2] [--set /ptr=value ...]
           [--variant 'NAME:/ptr=value;/ptr=value' ...] [--label NAME] [--out docs/validation]

At each frame asked it reads report.json: what the source has poured in
(liquid_sources.volume_added: the nozzle's content, then the patch's flux), the liquid the box
holds beyond the tank's 0.3 m², and their difference as a percentage of what came in. A run
that fails is measured on the frames it wrote, and its failure is a row of its own. Writes
jet_<label>.csv beside printing a table.
"""
import argparse
import os
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from study_common import (add_variant_study_arguments, frame_rows_study,  # noqa: E402
                          run_variant_study, write_study_table)

SCENE = os.path.join(os.path.dirname(HERE), "configs", "validation", "jet_2d.json")
TANK = 0.3  # the scene's tank: [0, 1] x [0, 0.3]


def rows_of(report, frames, common):
    """One row per frame asked that the run wrote."""
    rows = []
    for entry in report["frames"]:
        if entry["frame"] not in frames:
            continue
        added = entry["diagnostics"]["liquid_sources.volume_added"]
        liquid = sum(r["volume"] for r in entry["regions"] if r["phase"] == "liquid") - TANK
        rows.append(dict(common, frame=entry["frame"], time_s=f"{entry['time']:.4f}",
                         poured=f"{added:.6f}", in_the_box=f"{liquid:.6f}",
                         error_percent=f"{100 * (liquid / added - 1):+.2f}",
                         regions=len(entry["regions"])))
    return rows


study = frame_rows_study(SCENE, str, rows_of)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    add_variant_study_arguments(parser, "2,4,6,8",
                                os.path.join(os.path.dirname(HERE), "docs", "validation"))
    parser.set_defaults(resolutions="48")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as folder:
        rows = run_variant_study(args, study, folder)
    keys = ["variant", "tracker", "resolution", "frame", "time_s", "poured", "in_the_box",
            "error_percent", "regions", "wall_s", "status"]
    write_study_table(rows, keys, args, "jet")
    return 0


if __name__ == "__main__":
    sys.exit(main())
