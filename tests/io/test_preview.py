#!/usr/bin/python3
"""tools/preview.py (issue #21) draws what a frame holds: for a drop above a bath (2D, per-region
grids) and a 3D bubble, the PNG shows each region's inside in its colour, the drop above the
bath; a slice outside the grids is an error naming the extent.

    /usr/bin/python3 tests/io/test_preview.py <path/to/bubblesim>
"""
import json
import os
import subprocess
import sys
import tempfile
import unittest

import matplotlib.image
import numpy as np

BINARY = None  # set from argv[1]
PREVIEW = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(
    __file__)))), "tools", "preview.py")
# The first two colours of matplotlib's tab10 at alpha 0.6 over white, as tools/preview.py paints.
BATH = 0.6 * np.array([0.122, 0.467, 0.706]) + 0.4
DROP = 0.6 * np.array([1.000, 0.498, 0.055]) + 0.4


def scene(dimension):
    if dimension == 2:
        drop = {"type": "circle", "center": [0.5, 0.6], "radius": 0.1}
        level = {"type": "halfspace", "point": [0, 0.3], "normal": [0, 1]}
    else:
        drop = {"type": "sphere", "center": [0.5, 0.6, 0.5], "radius": 0.15}
        level = {"type": "halfspace", "point": [0, 0.3, 0], "normal": [0, 1, 0]}
    return {"name": f"preview{dimension}d", "dimension": dimension,
            "domain": {"size": [1.0] * dimension, "resolution": 32 if dimension == 2 else 16},
            "time": {"fps": 24, "frames": 1},
            "phases": {"water": {"kind": "liquid", "density": 1000},
                       "air": {"kind": "gas", "density": 1}},
            "ambient": {"name": "air", "phase": "air"},
            "regions": [{"name": "bath", "phase": "water", "shape": level},
                        {"name": "drop", "phase": "water", "shape": drop}],
            "output": {"grids": {"regions": True}}}


def painted(image, colour):
    """(row, column) of the pixels of that colour, rows counted from the top."""
    return np.argwhere(np.all(np.abs(image[:, :, :3] - colour) < 0.02, axis=2))


class Preview(unittest.TestCase):
    def frame(self, tmp, dimension):
        path = os.path.join(tmp, "scene.json")
        with open(path, "w") as f:
            json.dump(scene(dimension), f)
        out = os.path.join(tmp, "out")
        subprocess.run([BINARY, "run", path, "--out", out, "--backend", "cpu", "--threads", "2"],
                       check=True, capture_output=True)
        return os.path.join(out, "frame.0001.vdb")

    def preview(self, *args):
        return subprocess.run([sys.executable, PREVIEW, *args], capture_output=True, text=True)

    def test_each_region_in_its_colour(self):
        for dimension in (2, 3):
            with self.subTest(dimension=dimension), tempfile.TemporaryDirectory() as tmp:
                frame = self.frame(tmp, dimension)
                png = os.path.join(tmp, "frame.png")
                proc = self.preview(frame, "--out", png)
                self.assertEqual(proc.returncode, 0, proc.stderr)
                image = matplotlib.image.imread(png)
                bath, drop = painted(image, BATH), painted(image, DROP)
                print(f"{dimension}D: {len(bath)} bath and {len(drop)} drop pixels, "
                      f"image {image.shape[1]}x{image.shape[0]}", file=sys.stderr)
                self.assertGreater(len(bath), 1000)
                self.assertGreater(len(drop), 500)
                self.assertLess(drop[:, 0].max(), bath[:, 0].min())  # the drop above the bath

    def test_a_slice_outside_the_grids_is_an_error(self):
        with tempfile.TemporaryDirectory() as tmp:
            proc = self.preview(self.frame(tmp, 3), "--axis", "z", "--index", "99",
                                "--out", os.path.join(tmp, "x.png"))
            self.assertEqual(proc.returncode, 1)
            self.assertIn("outside the grids' z extent", proc.stderr)
            self.assertFalse(os.path.exists(os.path.join(tmp, "x.png")))


if __name__ == "__main__":
    BINARY = os.path.abspath(sys.argv.pop(1))
    sys.exit(0 if unittest.main(exit=False, verbosity=2).result.wasSuccessful() else 1)
