#!/usr/bin/python3
"""The default scene's bubble has no spike (issue #21): run configs/default.json (48 frames) with
each tracker and check every sixth frame with tools/surface_dips.py from all six axis
directions: no column of the bubble's level set reaches more than half a cell beyond the mean of
its four neighbours. The exact solution is smooth there, and a sphere of 8 cells dips 0.06.

Measured when written (2-core VM): the largest dips over frames 6-48 were 0.26 cells (mlsls)
and 0.20 (levelset); before the off-surface rule (method.mlsls.max_surface_offset) mlsls
reached 0.87 at the rear stagnation point (docs/rendering.md).

    /usr/bin/python3 tests/render/test_default_surface.py <path/to/bubblesim>
"""
import os
import subprocess
import sys
import tempfile
import unittest

import pyopenvdb as vdb

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "tools"))
import surface_dips  # noqa: E402

BINARY = None  # set from argv[1]
LIMIT = 0.5  # cells
FRAMES = range(6, 49, 6)


class DefaultSceneSurface(unittest.TestCase):
    def check(self, tracker):
        with tempfile.TemporaryDirectory() as out:
            subprocess.run([BINARY, "run", os.path.join(ROOT, "configs", "default.json"),
                            "--out", out, "--backend", "cpu", "--threads", "2",
                            "--set", f'/method/tracker="{tracker}"'],
                           check=True, capture_output=True)
            worst = (0.0, None, None)
            for frame in FRAMES:
                grid = vdb.read(os.path.join(out, f"bubble.{frame:04d}.vdb"), "bubble")
                phi, _ = surface_dips.dense(grid)
                for direction, (dip, column, _, _) in surface_dips.dips(
                        phi, surface_dips.DIRECTIONS).items():
                    if dip > worst[0]:
                        worst = (dip, frame, f"{direction} column {column}")
        print(f"{tracker}: largest dip {worst[0]:.2f} cells (frame {worst[1]}, {worst[2]})",
              file=sys.stderr)
        self.assertLessEqual(worst[0], LIMIT, f"{tracker}: frame {worst[1]}, {worst[2]}")

    def test_mlsls_bubble_has_no_spike(self):
        self.check("mlsls")

    def test_levelset_bubble_has_no_spike(self):
        self.check("levelset")


if __name__ == "__main__":
    BINARY = os.path.abspath(sys.argv.pop(1))
    sys.exit(0 if unittest.main(exit=False, verbosity=2).result.wasSuccessful() else 1)
