#!/usr/bin/python3
"""The shipped examples run and behave as they say.

- configs/examples/foam_2d.json (four touching gas bubbles in the Hysing case-1 fluids), with
  both trackers: the bubbles keep their volume, rise together and stay in contact (their gas-gas
  films hold). It failed with the levelset tracker (CFL, frame 19) and tripled its bubbles with
  mlsls while it used water and 24 cm air bubbles at 64², a breakup no tracker here resolves
  (docs/validation.md, foam example).
- configs/paper/rising_bubbles_2d.json at a quarter of its cells (64 x 96), 6 frames: its emitter
  releases bubbles on schedule as regions of their own, the tank gives up what each takes, the
  bubbles rise and keep their volume within the paper's 0.5%.
- configs/paper/rising_bubbles_3d.json at 32 x 48 x 32 with bubbles of 1.6-2.2 cells, 3 frames:
  the emitter releases spheres in 3D, each a region, and the tank gives up what each takes.
- configs/paper/jet_on_bubbles_3d.json at 48^3 (jets of 1.2 cells), 3 frames: its four sources
  pour at their patches' flux, the tank holds what came in, and the floating bubbles keep their
  volume within the paper's 0.5%.
- configs/paper/merging_bubbles_3d.json at 48^3 (bubbles of about 3.8 cells), 2 short frames
  with the smallest bubble merged at each: the merges come, each takes the smallest bubble, and
  the gas keeps its volume within 0.5%.
- configs/paper/droplet_and_bubbles_3d.json at 48^3, 9 frames: the droplet falls into the tank
  and merges with it, the falling bubbles come down onto the surface, and the liquid and the
  gas keep their volumes.
- configs/bench/many_bubbles_2d.json: one substep fills a pool with 2012 bubbles, each a region;
  the run goes on, and the interfaces' memory follows the bubbles, not regions x cells.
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
PAPER = os.path.join(ROOT, "configs", "paper")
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


def run(scene, frames, out, *settings, folder=EXAMPLES):
    command = [BINARY, "run", os.path.join(folder, scene), "--out", out, "--backend", "cpu",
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


class RisingBubblesScene(unittest.TestCase):
    def test_the_emitter_releases_bubbles_on_schedule_and_they_rise(self):
        frames = 6
        with tempfile.TemporaryDirectory(prefix="bubblesim_rising_") as out:
            report = run("rising_bubbles_2d.json", frames, out, "/domain/resolution=[64,96]",
                         folder=PAPER)
        self.assertEqual(report["status"], "complete")
        emitted = [(f["frame"], e) for f in report["frames"] for e in f["events"]]
        last = {r["name"]: r for r in report["frames"][-1]["regions"]}
        first_seen = {}
        for f in report["frames"]:
            for r in f["regions"]:
                first_seen.setdefault(r["name"], r)
        drift = {e["regions"][0]: last[e["regions"][0]]["volume"] / e["volumes"][0] - 1
                 for _, e in emitted}
        rise = {n: last[n]["centroid"][1] - first_seen[n]["centroid"][1] for n in drift}
        print("rising bubbles 64 x 96: emitted " + " ".join(
                  f"{e['regions'][0]}@{f}" for f, e in emitted)
              + "; volume since emission " + " ".join(f"{d:+.2%}" for d in drift.values())
              + "; rise " + " ".join(f"{r:.3f}" for r in rise.values()))
        # 12 per second from t = 0: due at 0, 1/12, 1/6 and 1/4 s (the end of frame 6). Each
        # comes at its time or later: where its box has no room the emitter waits, and says so.
        # Measured when written (2-core VM): frames 1, 2 and 4; the fourth waited in frame 6.
        self.assertIn(len(emitted), (3, 4))
        for k, (f, e) in enumerate(emitted):
            self.assertGreaterEqual(e["time"], k / 12 - 1e-9)
        for f in report["frames"]:
            owed = min(4, math.floor(f["time"] * 12 + 1e-9) + 1)
            made = sum(1 for g, _ in emitted if g <= f["frame"])
            if made < owed:  # behind its schedule at the frame's end: it waited in the frame
                self.assertEqual(f["diagnostics"]["emit_bubbles.emitters_waiting"], 1.0,
                                 f"frame {f['frame']}")
        for n, (_, e) in enumerate(emitted, start=1):
            self.assertEqual((e["kind"], e["regions"], e["reason"]),
                             ("emit", [f"nozzle.{n}", "tank"], "/emitters/0"))
            self.assertAlmostEqual(e["volumes"][1], e["volumes"][0], delta=1e-12)
            # Radii 0.04-0.06 by the Heaviside ramp at 2.6-3.8 cells: within 3% of the circles.
            self.assertGreater(e["volumes"][0], 0.97 * math.pi * 0.04 ** 2)
            self.assertLess(e["volumes"][0], 1.03 * math.pi * 0.06 ** 2)
            self.assertEqual(last[f"nozzle.{n}"]["phase"], "gas")
        self.assertEqual([f for f, _ in emitted][:2], [1, 2])  # t = 0 and 1/12 s (frame 2)
        self.assertGreater(rise["nozzle.1"], 0.02)  # buoyancy lifts the first bubble
        # The paper's target, 0.5% per bubble (levelset with its volume correction, the scene's
        # tracker). Measured when written: -0.06%, -0.02%, -0.05%.
        for name, d in drift.items():
            self.assertLess(abs(d), 0.005, name)


    def test_in_3d_the_emitter_releases_spheres(self):
        with tempfile.TemporaryDirectory(prefix="bubblesim_rising3d_") as out:
            report = run("rising_bubbles_3d.json", 3, out, "/domain/resolution=[32,48,32]",
                         "/emitters/0/radius=[0.05,0.07]", "/emitters/0/rate=24", folder=PAPER)
        self.assertEqual(report["status"], "complete")
        emitted = [e for f in report["frames"] for e in f["events"]]
        last = {r["name"]: r for r in report["frames"][-1]["regions"]}
        print("rising bubbles 3D 32 x 48 x 32: " + " ".join(
            f"{e['regions'][0]} {last[e['regions'][0]]['volume'] / e['volumes'][0] - 1:+.2%}"
            for e in emitted))
        # Due at 0, 1/24, 2/24 and 3/24 s: the first two in frame 1 (the second at its end).
        # Measured when written (2-core VM): all four, then -0.24%, -0.37%, -0.12%, 0.00%.
        self.assertIn(len(emitted), (3, 4))
        for n, e in enumerate(emitted, start=1):
            self.assertEqual((e["kind"], e["regions"]), ("emit", [f"nozzle.{n}", "tank"]))
            self.assertAlmostEqual(e["volumes"][1], e["volumes"][0], delta=1e-12)
            # Radii 0.05-0.07 (1.6-2.2 cells), with 10% for the Heaviside ramp at that size.
            self.assertGreater(e["volumes"][0], 0.9 * 4 / 3 * math.pi * 0.05 ** 3)
            self.assertLess(e["volumes"][0], 1.1 * 4 / 3 * math.pi * 0.07 ** 3)
            self.assertLess(abs(last[f"nozzle.{n}"]["volume"] / e["volumes"][0] - 1), 0.01)


class JetOnBubblesScene(unittest.TestCase):
    def test_the_jets_pour_into_the_tank_and_the_bubbles_keep_their_volume(self):
        with tempfile.TemporaryDirectory(prefix="bubblesim_jets_") as out:
            report = run("jet_on_bubbles_3d.json", 3, out, "/domain/resolution=48",
                         folder=PAPER)
        self.assertEqual(report["status"], "complete")
        frames = [{r["name"]: r for r in f["regions"]} for f in report["frames"]]
        added = [f["diagnostics"]["liquid_sources.volume_added"] for f in report["frames"]]
        tank = [f["tank"]["volume"] for f in frames]
        bubbles = [n for n in frames[0] if n != "tank" and frames[0][n]["phase"] == "gas"
                   and n != "sky"]
        drift = {n: frames[-1][n]["volume"] / frames[0][n]["volume"] - 1 for n in bubbles}
        print("jets on bubbles 48^3: poured " + " ".join(f"{a:.6f}" for a in added)
              + "; tank " + " ".join(f"{v:.6f}" for v in tank)
              + "; bubbles since frame 1 " + " ".join(f"{d:+.3%}" for d in drift.values()))
        # From frame 2 on every substep carries the patches' flux: the same each frame, near
        # four disks of radius 0.025 at 1 m/s for 1/24 s (5 faces of (1/48)^2 each here).
        per_frame = 4 * math.pi * 0.025 ** 2 / 24
        self.assertAlmostEqual(added[2] - added[1], added[1] - added[0], delta=1e-12)
        self.assertAlmostEqual(added[2] - added[1], per_frame, delta=0.15 * per_frame)
        # The tank holds what came in (levelset with its volume correction), to 2% of it.
        # Measured when written (2-core VM): +0.000725 for +0.000723.
        self.assertAlmostEqual(tank[2] - tank[0], added[2] - added[0],
                               delta=0.02 * (added[2] - added[0]))
        self.assertEqual(len(bubbles), 13)
        for n, d in drift.items():  # measured when written: within 0.07%
            self.assertLess(abs(d), 0.005, n)


class MergingBubblesScene(unittest.TestCase):
    def test_the_smallest_bubble_merges_and_the_gas_keeps_its_volume(self):
        with tempfile.TemporaryDirectory(prefix="bubblesim_merging_") as out:
            report = run("merging_bubbles_3d.json", 2, out, "/domain/resolution=48",
                         "/time/fps=200", "/time/frames=2", "/events/0/frame=1",
                         "/events/0/every=1", folder=PAPER)
        self.assertEqual(report["status"], "complete")
        frames = report["frames"]
        gas = [[r for r in f["regions"] if r["phase"] == "gas"] for f in frames]
        merges = [e for f in frames for e in f["events"] if e["kind"] == "merge"]
        print("merging bubbles 48^3: merges " + " ".join(
                  f"{e['regions'][1]}->{e['regions'][0]}" for e in merges)
              + "; gas regions " + " ".join(str(len(g)) for g in gas)
              + f"; gas volume {sum(r['volume'] for r in gas[1]) / sum(r['volume'] for r in gas[0]) - 1:+.3%}")
        self.assertEqual(len(merges), 2)
        self.assertEqual([len(g) for g in gas], [127, 126])
        # Frame 2's merge takes the smallest bubble of frame 1's end (to its motion since, 1%).
        smallest = min(r["volume"] for r in gas[0])
        self.assertAlmostEqual(min(merges[1]["volumes"]), smallest, delta=0.01 * smallest)
        self.assertLess(abs(sum(r["volume"] for r in gas[1]) / sum(r["volume"] for r in gas[0])
                            - 1), 0.005)


class DropletAndBubblesScene(unittest.TestCase):
    def test_the_droplet_merges_with_the_tank_and_the_bubbles_come_down(self):
        with tempfile.TemporaryDirectory(prefix="bubblesim_droplet_bubbles_") as out:
            report = run("droplet_and_bubbles_3d.json", 9, out, "/domain/resolution=48",
                         folder=PAPER)
        self.assertEqual(report["status"], "complete")
        frames = [{r["name"]: r for r in f["regions"]} for f in report["frames"]]
        merges = [(f["frame"], e["regions"]) for f in report["frames"] for e in f["events"]
                  if e["kind"] == "merge"]
        def total(frame, phase):  # the sky aside
            return sum(r["volume"] for n, r in frame.items() if r["phase"] == phase and n != "sky")
        liquid = [total(f, "liquid") for f in frames]
        gas = [total(f, "gas") for f in frames]
        print("droplet and bubbles 48^3: merges " + str(merges)
              + f"; liquid {liquid[-1] / liquid[0] - 1:+.3%}, gas {gas[-1] / gas[0] - 1:+.3%}"
              + "; falling bubbles' centroid y " + " ".join(
                  f"{frames[0][n]['centroid'][1]:.3f}->{frames[-1][n]['centroid'][1]:.3f}"
                  for n in ("falling_a", "falling_b", "falling_c")))
        # Measured when written (2-core VM, 22 s): the merge in frame 8; liquid and gas to 0.02%.
        self.assertIn(["tank", "droplet"], [m[1] for m in merges])
        self.assertNotIn("droplet", frames[-1])
        for v in liquid:
            self.assertLess(abs(v / liquid[0] - 1), 0.005)
        for v in gas:
            self.assertLess(abs(v / gas[0] - 1), 0.01)
        for n in ("falling_a", "falling_b", "falling_c"):
            self.assertLess(frames[-1][n]["centroid"][1], frames[0][n]["centroid"][1] - 0.1, n)


class ManyBubbles(unittest.TestCase):
    def test_two_thousand_regions_run_in_memory_that_follows_the_interfaces(self):
        bench = os.path.join(ROOT, "configs", "bench")
        with tempfile.TemporaryDirectory(prefix="bubblesim_many_") as out:
            report = run("many_bubbles_2d.json", 2, out, folder=bench)
        self.assertEqual(report["status"], "complete")
        last = report["frames"][-1]
        regions = len(last["regions"])
        cells = 512 * 512
        per_region_grids = regions * cells * 4  # one float grid per region over the domain
        held = last["memory"]["interface_bytes"]
        print(f"many bubbles: {regions} regions; interfaces {held} bytes "
              f"({held / per_region_grids:.2%} of one grid per region)")
        # Measured (2-core VM, cb4410f): 2040 regions (2039 bubbles and the pool), 0.9 s.
        self.assertGreater(regions, 2000)
        self.assertLess(held, 0.05 * per_region_grids)  # measured: 0.29%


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
