#!/usr/bin/python3
"""The oscillating drop's theory and measurement (issue #18), quick enough for CI.

    /usr/bin/python3 tests/validation/test_oscillating_drop.py <path-to-bubblesim>

(a) tools/capillary_theory.py reaches its known limits: Lamb's inviscid frequency (2D and 3D,
    equal and unequal densities) as the viscosity vanishes, and Lamb's damping of a drop in a
    vacuum, 2n(n-1) nu / R^2 (2D) and (n-1)(2n+1) nu / R^2 (3D), at small viscosity.
(b) configs/validation/oscillating_drop_2d.json at D/dx = 16 (32^2) with both trackers: 10 us in,
    the mode amplitude is the scene's within 1% (the mode shape starts exact); over a period and
    a half
    the drop swings through round to the other side, and the fitted frequency is within 6% of
    the theory (the study, tools/study_oscillating_drop.py, measures the accuracy over
    resolutions; docs/validation.md).
"""
import json
import math
import os
import subprocess
import sys
import tempfile
import unittest

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "tools"))
import capillary_theory  # noqa: E402
import study_oscillating_drop as study  # noqa: E402

BINARY = ""


class TheoryLimits(unittest.TestCase):
    def test_inviscid_limit_is_lambs_frequency(self):
        for dimension in (2, 3):
            for n, rho in ((2, (1.0, 1.0)), (3, (1.0, 0.1)), (4, (1.0, 1e-3))):
                omega0, omega, gamma = capillary_theory.damped_mode(
                    dimension, n, 0.25, 1.0, rho, (1e-9, 1e-9))
                self.assertLess(abs(omega / omega0 - 1), 1e-3, (dimension, n, rho))
                self.assertLess(gamma / omega, 1e-3, (dimension, n, rho))

    def test_drop_in_a_vacuum_damps_at_lambs_rate(self):
        nu, radius = 1e-4, 0.25
        for dimension in (2, 3):
            for n in (2, 3):
                _, _, gamma = capillary_theory.damped_mode(
                    dimension, n, radius, 1.0, (1.0, 1e-6), (nu, 1e-10))
                lamb = (2 * n * (n - 1) if dimension == 2 else (n - 1) * (2 * n + 1)) * nu / radius ** 2
                self.assertLess(abs(gamma / lamb - 1), 0.015, (dimension, n, gamma, lamb))

    def test_equal_fluids_damp_at_the_boundary_layer_rate(self):
        # nu -> 0 with rho, mu equal on both sides: a Stokes layer on each side of the interface
        # (velocity jump 2 n A R^{n-1}, thickness sqrt(2 nu / omega)) plus the bulk 2 n^2 nu/R^2
        radius, n = 0.25, 2
        for nu in (1e-6, 1e-7):
            _, omega, gamma = capillary_theory.damped_mode(2, n, radius, 1.0, (1.0, 1.0), (nu, nu))
            layer = n * math.sqrt(nu * omega / 2) / (2 * radius) + 2 * n * n * nu / radius ** 2
            self.assertLess(abs(gamma / layer - 1), 0.015, (nu, gamma, layer))

    def test_inviscid_frequencies_are_lambs_formulas(self):
        # 2D: n(n^2-1) sigma / ((rho_i + rho_o) R^3); 3D: 24 sigma / (3 rho_i + 2 rho_o) R^3, n = 2
        self.assertAlmostEqual(capillary_theory.inviscid_frequency(2, 2, 0.25, 1.0, 1.0, 1.0),
                               math.sqrt(6 / (2 * 0.25 ** 3)), places=12)
        self.assertAlmostEqual(capillary_theory.inviscid_frequency(3, 2, 0.5, 2.0, 1.0, 0.5),
                               math.sqrt(24 * 2.0 / ((3 + 1.0) * 0.5 ** 3)), places=12)


class QuickDrop(unittest.TestCase):
    def test_both_trackers_oscillate_near_the_theory(self):
        scene_file = os.path.join(ROOT, "configs", "validation", "oscillating_drop_2d.json")
        with open(scene_file) as f:
            p = study.scene_parameters(json.load(f))
        omega0, omega_th, gamma_th = capillary_theory.damped_mode(
            2, p["n"], p["radius"], p["sigma"], p["rho"], p["mu"])
        frames = math.ceil(1.5 * 2 * math.pi / omega_th * p["fps"])
        for tracker in ("mlsls", "levelset"):
            with self.subTest(tracker=tracker):
                # 10 microseconds in, the drop is the shape it was given
                times, amps = self.run_drop(scene_file, p, tracker, frames=1, fps=1e5)
                self.assertLess(abs(amps[1] / amps[0] - 1), 0.01, "the first frame's shape")
                times, amps = self.run_drop(scene_file, p, tracker, frames, p["fps"])
                swing = amps / amps[0]  # the scene's amplitude may have either sign
                self.assertLess(swing.min(), -0.5, "swings through round")
                omega, gamma, _ = study.fit_series(times, amps, omega_th, gamma_th, amps[0])
                print(f"{tracker}: omega {omega:.4g} ({omega / omega_th - 1:+.2%}), "
                      f"gamma {gamma:.3g} (theory {gamma_th:.3g})")
                self.assertLess(abs(omega / omega_th - 1), 0.06)

    @staticmethod
    def run_drop(scene_file, p, tracker, frames, fps):
        with tempfile.TemporaryDirectory() as out:
            subprocess.run([BINARY, "run", scene_file, "--out", out, "--threads", "2",
                            "--set", f"/method/tracker={tracker}",
                            "--set", "/domain/resolution=32", "--set", f"/time/frames={frames}",
                            "--set", f"/time/fps={fps}"], check=True, capture_output=True)
            times, amps, _, _ = study.measure_run(out, 2)
        return times, amps


if __name__ == "__main__":
    BINARY = os.path.abspath(sys.argv.pop(1))
    unittest.main(verbosity=2)
