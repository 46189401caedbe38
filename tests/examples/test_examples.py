#!/usr/bin/python3
"""The shipped examples run and behave as they say.

- configs/examples/foam_2d.json (four touching gas bubbles in the Hysing case-1 fluids), with
  both trackers: the bubbles keep their volume, rise together and stay in contact (their gas-gas
  films hold). It failed with the levelset tracker (CFL, frame 19) and tripled its bubbles with
  mlsls while it used water and 24 cm air bubbles at 64², a breakup no tracker here resolves
  (docs/validation.md, foam example).
- configs/examples/droplet_3d.json (levelset), first 4 frames: the droplet falls onto the bath and
  merges with it (the topology stage, a liquid merge), and the run goes through the impact, which
  the per-substep max_substeps prediction used to fail.

Usage: /usr/bin/python3 tests/examples/test_examples.py <path-to-bubblesim>
"""
import json
import math
import os
import subprocess
import sys
import tempfile
import unittest

try:
    import numpy as np
    import pyopenvdb as vdb
except ImportError:  # reported by the test that needs them
    vdb = None

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
EXAMPLES = os.path.join(ROOT, "configs", "examples")
FRAMES = 8
BINARY = None


def pieces(grid, shape):
    """Connected pieces (4-neighbour) of {phi < 0} in a 2D region grid of `shape` cells."""
    phi = np.full((shape[0], shape[1], 1), grid.background, dtype=np.float32)
    grid.copyToArray(phi, ijk=(0, 0, 0))
    inside = phi[:, :, 0] < 0
    seen = np.zeros_like(inside)
    count = 0
    for start in zip(*np.nonzero(inside)):
        if seen[start]:
            continue
        count += 1
        stack = [start]
        seen[start] = True
        while stack:
            i, j = stack.pop()
            for n in ((i + 1, j), (i - 1, j), (i, j + 1), (i, j - 1)):
                if 0 <= n[0] < shape[0] and 0 <= n[1] < shape[1] and inside[n] and not seen[n]:
                    seen[n] = True
                    stack.append(n)
    return count


def run(scene, frames, out, *settings):
    command = [BINARY, "run", os.path.join(EXAMPLES, scene), "--out", out, "--backend", "cpu",
               "--threads", "2", "--frames", f"{frames}-{frames}"]
    for setting in settings:
        command += ["--set", setting]
    proc = subprocess.run(command, capture_output=True, text=True, timeout=300)
    if proc.returncode != 0:
        raise AssertionError(f"{' '.join(command)} exited {proc.returncode}: {proc.stderr}")
    with open(os.path.join(out, "report.json")) as f:
        return json.load(f)


class FoamExample(unittest.TestCase):
    def check(self, tracker, volume_bound):
        with tempfile.TemporaryDirectory(prefix="bubblesim_foam_") as out:
            settings = [f'/method/tracker="{tracker}"']
            if tracker == "levelset":
                settings.append("/output/grids/particles=false")
            report = run("foam_2d.json", FRAMES, out, *settings)
            written = sorted(n for n in os.listdir(out) if n.endswith(".vdb"))
            self.assertIsNotNone(vdb, "/usr/bin/python3 needs numpy and pyopenvdb for this test")
            grids, _ = vdb.readAll(os.path.join(out, f"foam.{FRAMES:04d}.vdb"))
            split = {g.name: pieces(g, (64, 64)) for g in grids if g.name.startswith("bubble_")}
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
              + "; centroid gaps / 2R " + " ".join(f"{g:+.3f}" for g in gaps)
              + "; pieces " + " ".join(str(p) for p in split.values()))
        self.assertEqual(split, {n: 1 for n in first})  # no bubble broke up
        for n, d in drift.items():
            self.assertLess(abs(d), volume_bound, n)
        for n, r in rise.items():
            self.assertGreater(r, 0.01, n)  # buoyancy lifts every bubble
        for g in gaps:
            self.assertLess(abs(g), 0.3)  # neighbours stay in contact, none is pushed into another
        expected = ["foam.0008.vdb"] + (["foam_particles.0008.vdb"] if tracker == "mlsls" else [])
        self.assertEqual(written, expected)

    def test_mlsls(self):
        # Measured when written (CPU machine, 2 threads): drift within 0.07%, rise 0.020-0.025,
        # centroid gaps -0.18 to +0.04 of 2R, every bubble one piece (the old example, water and
        # 0.24 m bubbles, had 33-59 pieces per bubble at frame 8 with mlsls, 3-4 with levelset).
        self.check("mlsls", 0.005)

    def test_levelset(self):
        # Measured when written: drift -0.78% to +0.27%, rise 0.013-0.028, gaps -0.07 to -0.04.
        self.check("levelset", 0.03)


class DropletExample(unittest.TestCase):
    def test_droplet_falls_onto_the_bath_and_merges(self):
        with tempfile.TemporaryDirectory(prefix="bubblesim_droplet_") as out:
            report = run("droplet_3d.json", 4, out)
        self.assertEqual(report["status"], "complete")
        frames = [{r["name"]: r for r in f["regions"]} for f in report["frames"]]
        liquid = [sum(r["volume"] for r in f.values() if r["phase"] == "liquid") for f in frames]
        merges = [(f["frame"], e["regions"]) for f in report["frames"] for e in f["events"]
                  if e["kind"] == "merge"]
        print("droplet: centroid y (mm) " + " ".join(
                  f"{1e3 * f['droplet']['centroid'][1]:.2f}" if "droplet" in f else "merged"
                  for f in frames)
              + "; liquid volume vs frame 1 " + " ".join(f"{v / liquid[0] - 1:+.2%}" for v in liquid)
              + "; merges " + str(merges)
              + "; substeps " + " ".join(str(f["substeps"]) for f in report["frames"]))
        # Measured when written (2-core VM): the droplet merges in frame 2; liquid +0.36%,
        # +0.51%, +0.53% after frame 1 (before the topology stage, falling past the bath's
        # surface without merging: +0.72%, +0.52%, +0.46%).
        self.assertEqual(len(merges), 1)
        self.assertEqual(merges[0][1], ["bath", "droplet"])
        self.assertIn(merges[0][0], (2, 3, 4))
        self.assertNotIn("droplet", frames[-1])
        for v in liquid:
            self.assertLess(abs(v / liquid[0] - 1), 0.02)


if __name__ == "__main__":
    BINARY = os.path.abspath(sys.argv.pop(1))
    sys.exit(0 if unittest.main(exit=False, verbosity=2).result.wasSuccessful() else 1)
