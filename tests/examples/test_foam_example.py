#!/usr/bin/python3
"""The shipped foam example (configs/examples/foam_2d.json, four touching gas bubbles in the
Hysing case-1 fluids) runs with both trackers and behaves like foam: the bubbles keep their
volume, rise together and stay in contact (their gas-gas films hold). The example failed with the
levelset tracker (CFL blow-up at frame 19) and tripled its bubbles with mlsls while it used water
and 24 cm air bubbles at 64², a breakup no tracker here resolves (docs/validation.md, foam).

Usage: /usr/bin/python3 tests/examples/test_foam_example.py <path-to-bubblesim>
"""
import json
import math
import os
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCENE = os.path.join(ROOT, "configs", "examples", "foam_2d.json")
FRAMES = 8
BINARY = None


def run(tracker, out):
    command = [BINARY, "run", SCENE, "--out", out, "--backend", "cpu", "--threads", "2",
               "--frames", f"{FRAMES}-{FRAMES}", "--set", f'/method/tracker="{tracker}"']
    if tracker == "levelset":
        command += ["--set", "/output/grids/particles=false"]
    proc = subprocess.run(command, capture_output=True, text=True, timeout=300)
    if proc.returncode != 0:
        raise AssertionError(f"{' '.join(command)} exited {proc.returncode}: {proc.stderr}")
    with open(os.path.join(out, "report.json")) as f:
        return json.load(f)


class FoamExample(unittest.TestCase):
    def check(self, tracker, volume_bound):
        with tempfile.TemporaryDirectory(prefix="bubblesim_foam_") as out:
            report = run(tracker, out)
            written = sorted(n for n in os.listdir(out) if n.endswith(".vdb"))
        self.assertEqual(report["status"], "complete")
        self.assertEqual(len(report["frames"]), FRAMES)
        first = {r["name"]: r for r in report["frames"][0]["regions"] if r["id"] > 0}
        last = {r["name"]: r for r in report["frames"][-1]["regions"] if r["id"] > 0}
        drift = {n: last[n]["volume"] / first[n]["volume"] - 1 for n in first}
        rise = {n: last[n]["centroid"][1] - first[n]["centroid"][1] for n in first}
        radius = 0.12  # the scene's bubbles
        gaps = [math.dist(last[a]["centroid"], last[b]["centroid"]) / (2 * radius) - 1
                for a, b in (("bubble_sw", "bubble_se"), ("bubble_nw", "bubble_ne"),
                             ("bubble_sw", "bubble_nw"), ("bubble_se", "bubble_ne"))]
        print(f"{tracker}: volume drift over {FRAMES} frames "
              + " ".join(f"{n[-2:]} {d:+.2%}" for n, d in drift.items())
              + "; rise " + " ".join(f"{r:.3f}" for r in rise.values())
              + "; centroid gaps / 2R " + " ".join(f"{g:+.3f}" for g in gaps))
        for n, d in drift.items():
            self.assertLess(abs(d), volume_bound, n)
        for n, r in rise.items():
            self.assertGreater(r, 0.01, n)  # buoyancy lifts every bubble
        for g in gaps:
            self.assertLess(g, 0.1)  # neighbours stay in contact
        expected = ["foam.0008.vdb"] + (["foam_particles.0008.vdb"] if tracker == "mlsls" else [])
        self.assertEqual(written, expected)

    def test_mlsls(self):
        # Measured when written (CPU machine, 2 threads): drift within 0.07%, rise 0.020-0.025,
        # centroid gaps -0.18 to +0.04 of 2R.
        self.check("mlsls", 0.005)

    def test_levelset(self):
        # Measured when written: drift -0.78% to +0.27%, rise 0.013-0.028, gaps -0.07 to -0.04.
        self.check("levelset", 0.03)


if __name__ == "__main__":
    BINARY = os.path.abspath(sys.argv.pop(1))
    sys.exit(0 if unittest.main(exit=False, verbosity=2).result.wasSuccessful() else 1)
