#!/usr/bin/python3
"""tools/plateau_angles.py (issue #17) measures the angles at which three films meet from the
level sets of a frame: on frames written with OpenVDB here, three regions whose films leave a
junction at known angles (straight, and curved along Archimedean spirals, whose tangent at the
junction is known) within a liquid, it finds the one junction and its angles to 0.5 degrees, and
in 3D the dihedral angles along a tilted straight border to 0.5 degrees;
and on the paper's dry four-bubble cluster (configs/paper/four_bubbles_2d.json, at 48^2 for two
frames) it finds the cluster's two junctions of three bubbles.

    /usr/bin/python3 tests/io/test_plateau_angles.py <path/to/bubblesim>
"""
import json
import math
import os
import subprocess
import sys
import tempfile
import unittest

import numpy as np

try:
    import pyopenvdb as vdb
except ImportError:
    import openvdb as vdb

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "tools"))
import plateau_angles  # noqa: E402

BINARY = None  # set from argv[1]
N = 128
DX = 1.0 / N


def write_frame(path, phis, dx=DX):
    """The level sets as bubblesim writes them: cell (i, j) centred at ((i, j) + 0.5) dx."""
    grids = []
    for name, (phi, phase) in phis.items():
        g = vdb.FloatGrid(3 * dx)
        g.copyFromArray((phi[:, :, None] if phi.ndim == 2 else phi).astype(np.float32))
        g.name = name
        g.gridClass = vdb.GridClass.LEVEL_SET
        g.transform = vdb.createLinearTransform(
            [[dx, 0, 0, 0], [0, dx, 0, 0], [0, 0, dx, 0], [dx / 2, dx / 2, dx / 2, 1]])
        g["phase"] = phase
        grids.append(g)
    vdb.write(path, grids=grids)


def sector_level_sets(x, y, headings_deg, warp):
    """Level sets of three sectors around the origin of the plane coordinates (x, y)."""
    r = np.hypot(x, y)
    psi = np.arctan2(y, x) + warp * r
    edges = [math.radians(h) for h in headings_deg]
    phis = []
    for k in range(3):
        lo, width = edges[k], (edges[(k + 1) % 3] - edges[k]) % (2 * math.pi)
        into = (psi - lo) % (2 * math.pi)
        inside = into < width
        delta = np.where(inside, -np.minimum(into, width - into),
                         np.minimum(into - width, 2 * math.pi - into))
        phis.append(r * np.sin(np.clip(delta, -math.pi / 2, math.pi / 2)))
    return phis


def sectors(centre, headings_deg, warp, liquid_radius):
    """Three regions between films that leave `centre` at `headings_deg`; each film is the curve
    atan2(y, x) + warp * r = heading (warp 0: straight rays), whose tangent at the centre is the
    heading. Each level set is r sin(angular distance to its sector), the distance to the film
    on straight rays and a smooth function with the films as its zero set on curved ones; the
    three are cut by a liquid outside `liquid_radius`."""
    i, j = np.meshgrid(np.arange(N), np.arange(N), indexing="ij")
    x, y = (i + 0.5) * DX - centre[0], (j + 0.5) * DX - centre[1]
    r = np.hypot(x, y)
    phis = {f"bubble_{k}": (np.maximum(phi, r - liquid_radius), "air")
            for k, phi in enumerate(sector_level_sets(x, y, headings_deg, warp))}
    phis["liquid"] = (liquid_radius - r, "water")
    return phis


def border_3d(n, centre, direction, headings_deg, liquid_radius):
    """Three 3D regions meeting along a straight border through `centre` along `direction`:
    in every plane normal to it, the sectors above (dihedral angles = the sectors' angles),
    inside a liquid ball of `liquid_radius`, on an n^3 grid of the unit box."""
    dx = 1.0 / n
    t = np.array(direction, dtype=float) / np.linalg.norm(direction)
    e1 = np.cross(t, [1.0, 0.0, 0.0])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(t, e1)
    cells = np.stack(np.meshgrid(*[np.arange(n)] * 3, indexing="ij"), axis=-1)
    x = (cells + 0.5) * dx - np.array(centre)
    r = np.linalg.norm(x, axis=-1)
    phis = {f"bubble_{k}": (np.maximum(phi, r - liquid_radius), "air")
            for k, phi in enumerate(sector_level_sets(x @ e1, x @ e2, headings_deg, 0.0))}
    phis["liquid"] = (liquid_radius - r, "water")
    return phis, dx


class TestPlateauAngles(unittest.TestCase):
    def measure_written(self, headings, warp):
        with tempfile.TemporaryDirectory() as folder:
            path = os.path.join(folder, "frame.0001.vdb")
            write_frame(path, sectors((0.503, 0.497), headings, warp, 0.3))
            return plateau_angles.measure(path, "bubble_0,bubble_1,bubble_2")

    def check(self, headings, warp):
        rows = self.measure_written(headings, warp)
        self.assertEqual(len(rows), 1, rows)
        expected = sorted((headings[(k + 1) % 3] - headings[k]) % 360 for k in range(3))
        got = sorted(rows[0]["angles_degrees"])
        for e, g in zip(expected, got):
            self.assertAlmostEqual(g, e, delta=0.5, msg=f"{got} against {expected}")
        self.assertLess(np.hypot(rows[0]["position"][0] - 0.503,
                                 rows[0]["position"][1] - 0.497), 0.25 * DX, rows[0])

    def test_straight_films_give_their_angles(self):
        self.check([90, 215, 330], 0.0)

    def test_curved_films_give_their_tangents_angles(self):
        # warp 3: the films curve with radius about 1/(2 * 3) = 21 cells at the junction; a
        # chord at 6 cells would be off by about 8 degrees.
        self.check([80, 200, 330], 3.0)
        self.check([95, 230, 335], -3.0)

    def test_a_tilted_plateau_border_gives_its_dihedral_angles(self):
        headings = [90, 215, 330]
        phis, dx = border_3d(48, (0.503, 0.497, 0.51), (0.2, 0.3, 0.93), headings, 0.36)
        with tempfile.TemporaryDirectory() as folder:
            path = os.path.join(folder, "frame.0001.vdb")
            write_frame(path, phis, dx)
            rows = plateau_angles.measure(path, "bubble_0,bubble_1,bubble_2")
        fitted = [r for r in rows if r["angles_degrees"]]
        self.assertGreaterEqual(len(fitted), 5, rows)  # 35 cells long, 6 cells at each end left out
        expected = sorted((headings[(k + 1) % 3] - headings[k]) % 360 for k in range(3))
        for r in fitted:
            for e, g in zip(expected, sorted(r["angles_degrees"])):
                self.assertAlmostEqual(g, e, delta=0.5, msg=f"{r} against {expected}")

    def test_a_junction_that_the_liquid_touches_is_not_counted(self):
        with tempfile.TemporaryDirectory() as folder:
            path = os.path.join(folder, "frame.0001.vdb")
            phis = sectors((0.503, 0.497), [90, 210, 330], 0.0, 0.3)
            phis["liquid"], phis["bubble_2"] = phis["bubble_2"], phis["liquid"]
            rows = plateau_angles.measure(path_written(path, phis), "bubble_0,bubble_1")
            self.assertEqual(rows, [])

    def test_the_dry_four_bubble_cluster_has_two_junctions(self):
        with tempfile.TemporaryDirectory() as folder:
            out = os.path.join(folder, "out")
            done = subprocess.run(
                [BINARY, "run", os.path.join(ROOT, "configs", "paper", "four_bubbles_2d.json"),
                 "--set", "/domain/resolution=[48,48]", "--frames", "1-2", "--out", out,
                 "--threads", "2"], capture_output=True, text=True, timeout=300)
            self.assertEqual(done.returncode, 0, done.stderr)
            rows = plateau_angles.measure(os.path.join(out, "four_bubbles.0002.vdb"))
            triples = sorted(tuple(r["regions"]) for r in rows)
            self.assertEqual(triples, [("bubble_bottom", "bubble_left", "bubble_right"),
                                       ("bubble_left", "bubble_right", "bubble_top")], rows)
            for r in rows:
                self.assertIsNotNone(r["angles_degrees"], r)
                self.assertAlmostEqual(sum(r["angles_degrees"]), 360.0, delta=1e-6)


def path_written(path, phis):
    write_frame(path, phis)
    return path


if __name__ == "__main__":
    BINARY = sys.argv.pop(1)
    unittest.main()
