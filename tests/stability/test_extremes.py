#!/usr/bin/python3
"""Stability at the extremes (issue #5), CI-sized: every scene below runs to the end with exit 0
(the run itself stops with exit 70 on NaN/Inf), keeps the volume of each bubble within a
stated bound and logs the binding time-step limit — or, where the scene itself exceeds a limit,
fails before the first frame with a message that says what to change. A blow-up mid-run names
the frame and the stage and keeps every frame already written intact.

    /usr/bin/python3 tests/stability/test_extremes.py <path/to/bubblesim> [unittest args]

Full-size versions of these scenes belong to tools/study_accuracy_speed.py.
"""
import copy
import json
import math
import os
import subprocess
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(
    os.path.abspath(__file__)))), "tools"))
import study_common  # noqa: E402  (family_volumes)

try:
    import pyopenvdb as vdb
except ImportError:  # reported by the test that needs it
    vdb = None

BINARY = None  # set from argv[1]
OK, BAD_SCENE, INTERNAL = 0, 65, 70
DT_LIMITS = {"frame", "cfl", "capillary"}
# Volume drift bounds, relative, between the first and the last frame (measured values are
# printed and tabled in docs/accuracy-speed.md). These guard stability; accuracy is the study's.
SHORT_RUN = 0.05  # a bubble of >= 2 cells radius over 3 frames (volume control acts over ~25)
TINY_BUBBLE = 0.20  # radius 1.5 cells
SWIRL = 0.15  # a 3 m/s swirl that stretches the bubble over 3 frames
STATIC = 0.01  # a bubble at rest
# The mlsls bubble in a 3 m/s swirl over 12 frames at 48^2: 2.1e-2 at fe9bd3e, 3.4e-2 at b560fc4
# (the flow is chaotic at this size: any change to the tracker moves it), 8.2e-2 at 5485bd6;
# 1.55 before fe9bd3e.
SWIRL_830_MLSLS = 0.10
SWIRL_ENERGY = 2.5  # most substeps in a frame / substeps in the first frame (speed ratio)

# A 2D air bubble rising in water, 24 x 24 cells of 1/24 m, 3 frames at 24 fps.
RISING = {
    "name": "rising",
    "dimension": 2,
    "domain": {"size": [1.0, 1.0], "resolution": 24},
    "time": {"fps": 24, "frames": 3, "max_substeps": 400},
    "gravity": [0, -9.81],
    "surface_tension": 0.07,
    "phases": {
        "water": {"kind": "liquid", "density": 1000, "viscosity": 1e-3},
        "air": {"kind": "gas", "density": 1.2, "viscosity": 1.8e-5},
    },
    "ambient": {"name": "pool", "phase": "water"},
    "regions": [
        {"name": "bubble", "phase": "air",
         "shape": {"type": "circle", "center": [0.5, 0.35], "radius": 0.15}},
    ],
    "output": {"prefix": "f", "grids": {"surface": True, "velocity": False}},
    "method": {"tracker": "levelset"},
}


def scene(**changes):
    """RISING with changes at slash paths: scene(**{"time/cfl": 2})."""
    doc = copy.deepcopy(RISING)
    for path, value in changes.items():
        node = doc
        keys = path.split("/")
        for k in keys[:-1]:
            node = node[int(k)] if isinstance(node, list) else node.setdefault(k, {})
        node[keys[-1]] = value
    return doc


def circle(name, centre, radius):
    return {"name": name, "phase": "air",
            "shape": {"type": "circle", "center": list(centre), "radius": radius}}


class Extremes(unittest.TestCase):
    def setUp(self):
        self._tmp = tempfile.TemporaryDirectory(prefix="bubblesim_extremes_")
        self.tmp = self._tmp.name

    def tearDown(self):
        self._tmp.cleanup()

    def run_scene(self, doc, *extra, expect=OK):
        path = os.path.join(self.tmp, doc["name"] + ".json")
        with open(path, "w") as f:
            json.dump(doc, f)
        # One folder per run: a folder holds one scene's run (docs/batch.md "The output folder").
        self.runs = getattr(self, "runs", 0) + 1
        out = os.path.join(self.tmp, "out_%s_%d" % (doc["name"], self.runs))
        proc = subprocess.run([BINARY, "run", path, "--out", out, "--backend", "cpu", *extra],
                              capture_output=True, text=True, timeout=600)
        self.assertEqual(proc.returncode, expect, proc.stderr)
        report = None
        if os.path.exists(os.path.join(out, "report.json")):
            with open(os.path.join(out, "report.json")) as f:
                report = json.load(f)
        return proc, report, out

    def assert_stable(self, doc, volume_bound, *extra, regions=None):
        """Exit 0, a complete report, dt_limit logged, each bubble within volume_bound of its
        first-frame volume (relative)."""
        _, report, _ = self.run_scene(doc, *extra)
        self.assertEqual(report["status"], "complete")
        for row in report["frames"]:
            self.assertIn(row["dt_limit"], DT_LIMITS)
            self.assertGreaterEqual(row["substeps"], 1)
        # Each bubble with the regions split from it (docs/method.md §4 step 4).
        first = study_common.family_volumes(report["frames"][0]["regions"], report)
        last = study_common.family_volumes(report["frames"][-1]["regions"], report)
        names = regions or [r["name"] for r in doc["regions"]]
        for name in names:
            self.assertGreater(first[name], 0, name)
            drift = abs(last[name] / first[name] - 1)
            print(f"  {doc['name']}: {name} volume drift {drift:.2e} (bound {volume_bound:g})",
                  file=sys.stderr)
            self.assertLessEqual(drift, volume_bound, f"{name}: volume drift {drift:.3g}")
        return report

    def test_density_ratio_1_to_1e4(self):
        for gas_density in (1000.0, 0.1):  # ratio 1 and 1e4
            for tracker in ("levelset", "mlsls"):
                with self.subTest(ratio=1000 / gas_density, tracker=tracker):
                    self.assert_stable(scene(**{"phases/air/density": gas_density,
                                                "method/tracker": tracker,
                                                "name": f"ratio_{tracker}"}), SHORT_RUN)

    def test_surface_tension_zero_to_capillary_dominated(self):
        report = self.assert_stable(scene(surface_tension=0.0, name="no_tension"), SHORT_RUN)
        self.assertNotIn("interface_curvature", report["frames"][0]["stages"])
        # gamma = 50 N/m: the capillary limit (~1.4e-3 s) binds, far below the CFL limit.
        report = self.assert_stable(scene(surface_tension=50.0, name="strong_tension",
                                          **{"gravity": [0, 0]}), SHORT_RUN)
        self.assertEqual({r["dt_limit"] for r in report["frames"]}, {"capillary"})

    def test_viscosity_zero_to_high(self):
        self.assert_stable(scene(**{"phases/water/viscosity": 0.0, "phases/air/viscosity": 0.0,
                                    "name": "inviscid"}), SHORT_RUN)
        # mu = 100 Pa s (honey x 10): the implicit solve keeps it stable at the advective dt.
        self.assert_stable(scene(**{"phases/water/viscosity": 100.0,
                                    "phases/air/viscosity": 1.0, "name": "viscous"}), SHORT_RUN)

    def test_small_bubbles_of_1_5_2_and_3_cells(self):
        dx = 1.0 / 24
        for cells in (1.5, 2.0, 3.0):
            for tracker in ("levelset", "mlsls"):
                with self.subTest(radius_cells=cells, tracker=tracker):
                    doc = scene(regions=[circle("bubble", (0.5, 0.5), cells * dx)],
                                name=f"small_{tracker}",
                                **{"method/tracker": tracker})
                    self.assert_stable(doc, TINY_BUBBLE if cells < 2 else SHORT_RUN)

    def test_a_thousand_regions(self):
        # 32 x 32 = 1024 bubbles of radius 1.5 cells on a 128^2 grid, 4 cells apart.
        n, cells = 32, 128
        dx = 1.0 / cells
        regions = [circle(f"b{i}_{j}", ((4 * i + 2) * dx, (4 * j + 2) * dx), 1.5 * dx)
                   for i in range(n) for j in range(n)]
        doc = scene(regions=regions, name="thousand", surface_tension=0.0,
                    **{"domain/resolution": cells, "time/frames": 2, "time/fps": 200,
                       "output/grids": {"surface": True, "regions": False}})
        report = self.assert_stable(doc, TINY_BUBBLE, regions=["b0_0", "b16_16", "b31_31"])
        self.assertEqual(len(report["frames"][0]["regions"]), n * n + 1)

    def test_cfl_from_0_25_to_2(self):
        for cfl in (0.25, 2.0):
            for tracker in ("levelset", "mlsls"):
                with self.subTest(cfl=cfl, tracker=tracker):
                    # A fast flow (initial swirl of 3 m/s) so that the CFL limit binds.
                    doc = scene(**{"time/cfl": cfl, "method/tracker": tracker,
                                   "name": f"cfl_{tracker}", "surface_tension": 0.0,
                                   "velocity": {"initial": {
                                       "x": "-3*sin(pi*x)^2*sin(2*pi*y)",
                                       "y": "3*sin(pi*y)^2*sin(2*pi*x)"}}})
                    report = self.assert_stable(doc, SWIRL)
                    self.assertIn("cfl", {r["dt_limit"] for r in report["frames"]})
                    substeps = report["frames"][0]["substeps"]
                    # 3 m/s, dx = 1/24, frame 1/24 s: about 3/cfl substeps in the first frame.
                    self.assertGreaterEqual(substeps, int(2.0 / cfl))

    def test_swirl_at_density_ratio_830_keeps_its_energy(self):
        # A 3 m/s swirl around an air bubble in water, no gravity, 48^2, 12 frames: kinetic
        # energy cannot grow in a closed box, so neither can the CFL-bound substep count. Before
        # MacCormack went first-order next to density jumps (core/flow/advection_kernels.h) the
        # flow reached 47 m/s (95 substeps) and the mlsls bubble grew by 155%.
        for tracker in ("levelset", "mlsls"):
            with self.subTest(tracker=tracker):
                doc = scene(**{"name": f"swirl830_{tracker}", "method/tracker": tracker,
                               "gravity": [0, 0], "domain/resolution": 48,
                               "time/frames": 12, "time/max_substeps": 2000,
                               "velocity": {"initial": {
                                   "x": "-3*sin(pi*x)^2*sin(2*pi*y)",
                                   "y": "3*sin(pi*y)^2*sin(2*pi*x)"}}})
                bound = SWIRL_830_MLSLS if tracker == "mlsls" else SWIRL
                report = self.assert_stable(doc, bound)
                substeps = [r["substeps"] for r in report["frames"]]
                print(f"  swirl830_{tracker}: substeps {substeps}", file=sys.stderr)
                self.assertLessEqual(max(substeps), SWIRL_ENERGY * substeps[0], substeps)

    def test_zero_gravity(self):
        report = self.assert_stable(scene(gravity=[0, 0], name="weightless"), STATIC)
        bubble = next(r for r in report["frames"][-1]["regions"] if r["name"] == "bubble")
        self.assertAlmostEqual(bubble["centroid"][1], 0.35, delta=0.1 / 24)  # stays put

    def test_static_bubble_for_ten_thousand_steps(self):
        # 16^2, gamma = 1, equal densities: 10^4 capillary-limited steps in 10 frames.
        dx = 1.0 / 16
        capillary_dt = (2 * dx ** 3 / (4 * math.pi)) ** 0.5  # core/sim/time_step_limits.cpp
        doc = scene(name="static_long", gravity=[0, 0], surface_tension=1.0,
                    regions=[circle("bubble", (0.5, 0.5), 0.3)],
                    **{"domain/resolution": 16, "phases/water/density": 1.0,
                       "phases/water/viscosity": 0.01, "phases/air/density": 1.0,
                       "phases/air/viscosity": 0.01, "time/frames": 10,
                       "time/fps": 1 / (999.5 * capillary_dt),
                       "time/max_substeps": 1001})
        report = self.assert_stable(doc, STATIC, "--frames", "10")
        self.assertGreaterEqual(sum(r["substeps"] for r in report["frames"]), 10000)

    def test_bubbles_touching_walls_and_each_other(self):
        r = 0.15
        regions = [circle("left", (r, 0.5), r),  # touches the x- wall
                   circle("right", (3 * r, 0.5), r),  # touches "left"
                   circle("floor", (0.75, r), r)]  # touches the floor
        for tracker in ("levelset", "mlsls"):
            with self.subTest(tracker=tracker):
                self.assert_stable(scene(regions=regions, name=f"touching_{tracker}",
                                         **{"method/tracker": tracker}), SHORT_RUN)

    def test_capillary_limit_beyond_max_substeps_fails_before_the_run(self):
        doc = scene(surface_tension=500.0, name="too_stiff", **{"time/max_substeps": 10})
        proc, report, out = self.run_scene(doc, expect=BAD_SCENE)
        self.assertIn("/time/max_substeps", proc.stderr)
        self.assertIn("capillary limit", proc.stderr)
        self.assertIn("raise /time/max_substeps to", proc.stderr)
        self.assertFalse(os.path.exists(out), "nothing may be written before the run starts")

    def failing_mid_run(self, name, expression, expect):
        """A prescribed velocity that changes at t = 0.1 s (in frame 3 of 24 fps): the run stops
        in frame 3 with that frame named; frames 1 and 2 stay on disk, intact."""
        self.assertIsNotNone(vdb, "/usr/bin/python3 needs pyopenvdb for this test")
        doc = scene(name=name, velocity={"prescribed": {"x": expression, "y": "0"}},
                    **{"time/frames": 5})
        proc, report, out = self.run_scene(doc, expect=expect)
        self.assertTrue(report["status"].startswith("failed in frame 3: "), report["status"])
        self.assertEqual([r["frame"] for r in report["frames"]], [1, 2])
        files = sorted(n for n in os.listdir(out) if n.endswith(".vdb"))
        self.assertEqual(files, ["f.0001.vdb", "f.0002.vdb"])  # frame 3 never reaches disk
        for name in files:
            grids, _ = vdb.readAll(os.path.join(out, name))
            self.assertIn("surface", [g.name for g in grids])
        return proc

    def test_cfl_violation_mid_run_names_the_frame_and_keeps_written_frames(self):
        # 1e39 m/s from t = 0.1 s: the CFL limit needs more than max_substeps in frame 3.
        proc = self.failing_mid_run("cfl_violation", "t > 0.1 ? 1e39 : 0.5", INTERNAL)
        self.assertIn("frame 3: the cfl limit", proc.stderr)
        self.assertIn("/time/max_substeps", proc.stderr)

    def test_velocity_turning_nan_mid_run_names_frame_and_place(self):
        # Found while running, so the frame fails (exit 70), naming the expression and the time.
        proc = self.failing_mid_run("nan_velocity", "t > 0.1 ? sqrt(-1) : 0.5", INTERNAL)
        self.assertIn("/velocity/prescribed/x", proc.stderr)
        self.assertIn("at t = 0.104167 s", proc.stderr)

if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit("usage: test_extremes.py <path/to/bubblesim> [unittest args]")
    BINARY = os.path.abspath(sys.argv[1])
    unittest.main(argv=[sys.argv[0]] + sys.argv[2:], verbosity=2)
