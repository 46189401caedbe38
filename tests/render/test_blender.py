#!/usr/bin/python3
"""The frames in a real Blender (issue #21): tools/blender_frames.py imports a frame headless,
meshes the bubble's level set with Volume to Mesh, and its mesh volume agrees with report.json
within the mesh's own discretisation error; a Cycles render of it is a picture. Exit 77 (ctest:
skipped) where no `blender` is on PATH: `BUBBLESIM_BLENDER=1 bash tools/setup.sh` installs it.

The mesh is a second-order approximation of the zero level: measured when written (Blender
3.4.1 from Debian, 2-core VM), a sphere of R = 6 and 12 cells meshed 3.83% and 1.00% below the
report's volume, ≈ 1.4 (Δx/R)². The test asks for |error| ≤ 2 (Δx/R)² at R = 8 cells and an
error at least 3 times smaller at R = 16 cells.

    /usr/bin/python3 tests/render/test_blender.py <path/to/bubblesim>
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import matplotlib.image
import numpy as np

BINARY = None  # set from argv[1]
SCRIPT = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(
    __file__)))), "tools", "blender_frames.py")
SKIP = 77
RADIUS = 0.25  # m, in a unit box


def scene(resolution):
    return {"name": "blender", "dimension": 3,
            "domain": {"size": [1.0, 1.0, 1.0], "resolution": resolution},
            "time": {"fps": 24, "frames": 1}, "gravity": [0, -1, 0],
            "phases": {"water": {"kind": "liquid", "density": 1000},
                       "air": {"kind": "gas", "density": 1}},
            "ambient": {"name": "pool", "phase": "water"},
            "regions": [{"name": "bubble", "phase": "air",
                         "shape": {"type": "sphere", "center": [0.5, 0.45, 0.5], "radius": RADIUS}}],
            "output": {"up_axis": "z", "grids": {"regions": True}}}


def blender(*args):
    proc = subprocess.run(["blender", "-b", "--factory-startup", "--python-exit-code", "1",
                           "--python", SCRIPT, "--", *args],
                          capture_output=True, text=True, timeout=600)
    if proc.returncode != 0:
        raise AssertionError(f"blender exited {proc.returncode}: {proc.stdout[-2000:]}{proc.stderr}")
    return [json.loads(line.split(" ", 1)[1]) for line in proc.stdout.splitlines()
            if line.startswith("bubblesim-mesh ")]


class Blender(unittest.TestCase):
    def frame(self, tmp, resolution):
        path = os.path.join(tmp, f"scene{resolution}.json")
        with open(path, "w") as f:
            json.dump(scene(resolution), f)
        out = os.path.join(tmp, f"out{resolution}")
        subprocess.run([BINARY, "run", path, "--out", out, "--backend", "cpu"], check=True,
                       capture_output=True)
        with open(os.path.join(out, "report.json")) as f:
            report = json.load(f)
        volume = next(r["volume"] for r in report["frames"][0]["regions"] if r["name"] == "bubble")
        return os.path.join(out, "frame.0001.vdb"), volume

    def test_mesh_volumes_converge_to_the_report(self):
        errors = []
        with tempfile.TemporaryDirectory() as tmp:
            for resolution in (32, 64):
                frame, volume = self.frame(tmp, resolution)
                meshes = blender(frame, "--grids", "bubble")
                self.assertEqual([m["grid"] for m in meshes], ["bubble"])
                errors.append(meshes[0]["volume"] / volume - 1)
                cells = RADIUS * resolution
                print(f"R = {cells:g} cells: {meshes[0]['vertices']} vertices, mesh volume "
                      f"{meshes[0]['volume']:.6g} against the report's {volume:.6g} "
                      f"({errors[-1]:+.2%}; bound {2 / cells ** 2:.2%})", file=sys.stderr)
        self.assertLessEqual(abs(errors[0]), 2 / (RADIUS * 32) ** 2)
        self.assertLessEqual(abs(errors[1]), abs(errors[0]) / 3)

    def test_a_render_is_a_picture(self):
        with tempfile.TemporaryDirectory() as tmp:
            frame, _ = self.frame(tmp, 32)
            blender(frame, "--grids", "bubble", "--render", tmp, "--samples", "4",
                    "--size", "160x120")
            image = matplotlib.image.imread(os.path.join(tmp, "frame.0001.png"))
        self.assertEqual(image.shape[:2], (120, 160))
        self.assertGreater(float(np.std(image[:, :, :3])), 0.01)  # not one flat colour


if __name__ == "__main__":
    BINARY = os.path.abspath(sys.argv.pop(1))
    if shutil.which("blender") is None:
        print("no blender on PATH: skipped (BUBBLESIM_BLENDER=1 bash tools/setup.sh installs it)")
        sys.exit(SKIP)
    sys.exit(0 if unittest.main(exit=False, verbosity=2).result.wasSuccessful() else 1)
