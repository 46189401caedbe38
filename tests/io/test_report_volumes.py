#!/usr/bin/python3
"""report.json's per-region volume and centroid are those of the level sets the frame writes
(issue #16): a renderer or a study that measures the frame file finds the figures the report
states. For a rising 2D bubble and a 3D bubble over a few frames, each region's grid is read
back with pyopenvdb, densified over the domain (inactive voxels read +-background after the
signed flood fill), and its volume and centroid taken with the report's rule (the one-cell
Heaviside ramp H = clamp(1/2 - phi/dx, 0, 1) at cell centres, core/regions/region_statistics.cpp).
They must agree within 0.1% (volume) and 0.1% of dx (centroid); the frame stores phi as float.

    /usr/bin/python3 tests/io/test_report_volumes.py <path/to/bubblesim>
"""
import json
import os
import subprocess
import sys
import tempfile
import unittest

import numpy as np
import pyopenvdb as vdb

BINARY = None  # set from argv[1]


def scene(dimension):
    circle = {"type": "circle", "center": [0.5, 0.35], "radius": 0.17} if dimension == 2 else \
        {"type": "sphere", "center": [0.5, 0.35, 0.5], "radius": 0.17}
    return {
        "name": "volumes%dd" % dimension,
        "dimension": dimension,
        "gravity": [0, -9.8] if dimension == 2 else [0, -9.8, 0],
        "surface_tension": 0.5,
        "domain": {"size": [1.0] * dimension, "resolution": 32 if dimension == 2 else 20},
        "time": {"fps": 30, "frames": 3},
        "phases": {"water": {"kind": "liquid", "density": 1000, "viscosity": 0.1},
                   "air": {"kind": "gas", "density": 10, "viscosity": 0.01}},
        "ambient": {"name": "pool", "phase": "water"},
        "regions": [{"name": "bubble", "phase": "air", "shape": circle}],
        "output": {"prefix": "v", "grids": {"surface": False, "regions": True, "velocity": False}},
    }


def dense(grid, resolution, dimension):
    """The grid's values at the domain's cells, index (i, j[, k]); 2D frames hold layer k = 0."""
    shape = tuple(resolution) + ((1,) if dimension == 2 else ())
    values = np.zeros(shape, dtype=np.float32)
    grid.copyToArray(values, ijk=(0, 0, 0))
    return values


def statistics(grid, resolution, dimension, dx):
    phi = dense(grid, resolution, dimension).astype(np.float64)
    h = np.clip(0.5 - phi / dx, 0.0, 1.0)
    weight = h.sum()
    centres = np.meshgrid(*[np.arange(n) for n in phi.shape], indexing="ij")
    centroid = []
    for axis in range(dimension):
        index_moment = (h * centres[axis]).sum() / weight
        # The frame's transform maps index (i, j, k) to that cell's centre.
        point = [0.0, 0.0, 0.0]
        point[axis] = index_moment
        centroid.append(grid.transform.indexToWorld(tuple(point))[axis])
    return weight * dx ** dimension, centroid


class ReportMatchesFrames(unittest.TestCase):
    def check(self, dimension):
        doc = scene(dimension)
        with tempfile.TemporaryDirectory(prefix="bubblesim-volumes-") as tmp:
            path = os.path.join(tmp, "scene.json")
            with open(path, "w") as f:
                json.dump(doc, f)
            out = os.path.join(tmp, "out")
            proc = subprocess.run([BINARY, "run", path, "--out", out], capture_output=True,
                                  text=True, timeout=300)
            self.assertEqual(proc.returncode, 0, proc.stderr)
            with open(os.path.join(out, "report.json")) as f:
                report = json.load(f)
            resolution = [doc["domain"]["resolution"]] * dimension
            dx = 1.0 / resolution[0]
            self.assertEqual(len(report["frames"]), doc["time"]["frames"])
            for row in report["frames"]:
                grids = {g.name: g for g in vdb.readAll(os.path.join(out, row["file"]))[0]}
                for region in row["regions"]:
                    with self.subTest(frame=row["frame"], region=region["name"]):
                        volume, centroid = statistics(grids[region["name"]], resolution,
                                                      dimension, dx)
                        self.assertAlmostEqual(volume / region["volume"], 1.0, delta=1e-3)
                        for axis in range(dimension):
                            self.assertAlmostEqual(centroid[axis], region["centroid"][axis],
                                                   delta=1e-3 * dx)

    def test_2d(self):
        self.check(2)

    def test_3d(self):
        self.check(3)


if __name__ == "__main__":
    BINARY = os.path.abspath(sys.argv.pop(1))
    unittest.main(verbosity=2)
