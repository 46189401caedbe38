#!/usr/bin/python3
"""Failure reports that say what happened (issue #20): a scene whose numbers are physically
meaningless is rejected by `validate` and `run` with the range, numbers in messages are
readable, the JSON pointer of a number too large for a double is that number's, and a
checkpoint with garbage sizes is skipped at once, and a long path is cut to a readable length.

    /usr/bin/python3 tests/cli/test_messages.py <path/to/bubblesim> [unittest args]
"""
import os
import sys
import time
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import test_cli  # noqa: E402  (the helpers and the tiny scene)
from test_cli import CliTestCase, tiny  # noqa: E402


class Messages(CliTestCase):
    def test_meaningless_magnitudes_are_rejected_with_their_range(self):
        cases = [("gravity", [0, 1e300], "/gravity/1"),
                 ("time/fps", 1e300, "/time/fps"),
                 ("phases/water/density", 1e-300, "/phases/water/density"),
                 ("phases/air/viscosity", 1e300, "/phases/air/viscosity"),
                 ("surface_tension", 1e300, "/surface_tension")]
        for path, value, pointer in cases:
            with self.subTest(pointer=pointer):
                self.assert_scene_fails(tiny(**{path: value}), pointer, "must be within",
                                        "physical range")

    def test_values_that_cannot_run_are_rejected_by_validate(self):
        # Each of these passed validate and failed the run with exit 70 (8370243).
        cases = [("time/fps", 1e-300, "/time/fps", "1e-06"),
                 ("time/cfl", 1e-300, "/time/cfl", "0.01"),
                 ("method/pressure", {"tolerance": 1e-300}, "/method/pressure/tolerance", "1e-14")]
        for path, value, pointer, bound in cases:
            with self.subTest(pointer=pointer):
                self.assert_scene_fails(tiny(**{path: value}), pointer, "must be within", bound)

    def test_a_name_too_long_for_a_file_name_is_refused(self):
        self.assert_scene_fails(tiny(name="n" * 101), "/name", "101 bytes long, at most 100")

    def test_an_overflow_in_a_set_value_is_pointed_at(self):
        scene = self.write("s.json", tiny())
        proc = test_cli.bubblesim("validate", scene, "--set", "/gravity=[0,1e999]")
        self.assertEqual(proc.returncode, test_cli.BAD_SCENE, proc.stderr)
        self.assert_where(proc, "/gravity/1", "number overflow")
        # In a sweep, the --vary argument is named too.
        vary = "/gravity=[0,-9.8],[0,1e999]"
        proc = test_cli.bubblesim("sweep", scene, "--vary", vary)
        self.assertEqual(proc.returncode, test_cli.BAD_SCENE, proc.stderr)
        self.assert_where(proc, "--vary " + vary, "/gravity/1", "number overflow")

    def test_sizes_and_advice_in_messages_are_readable(self):
        # 1e9 cells a side: the memory estimate in three significant digits, not 18.
        scene = self.write("big.json", tiny(**{"domain/resolution": [1000000000, 1000000000]}))
        proc = test_cli.bubblesim("validate", scene)
        self.assertEqual(proc.returncode, test_cli.BAD_SCENE, proc.stderr)
        line = self.error_line(proc)
        self.assertRegex(line, r"about [0-9.e+]{1,9} EiB", line)
        # A grid too fine for its surface tension at any frame rate: no advice past the format's
        # limits (max_substeps 2e9, fps 1e9), but what can help.
        fine = tiny(**{"domain/size": [1e-9, 1e-9], "domain/resolution": 16,
                       "regions/0/shape/center": [5e-10, 5e-10],
                       "regions/0/shape/radius": 2e-10, "surface_tension": 0.07})
        proc = test_cli.bubblesim("validate", self.write("fine.json", fine))
        self.assertEqual(proc.returncode, test_cli.BAD_SCENE, proc.stderr)
        line = self.error_line(proc)
        self.assertIn("coarsen /domain/resolution", line)
        self.assertNotIn("raise /time/max_substeps to", line)

    def test_control_bytes_in_a_message_are_escaped(self):
        # A terminal escape in a key (JSON's \u001b): the unknown-key message shows it as \x1b.
        text = test_cli.json.dumps(tiny())
        path = self.write("esc.json", text.replace('"name": "tiny"',
                                                   '"na\\u001b[31mme": 1, "name": "tiny"'))
        proc = test_cli.bubblesim("validate", path)
        self.assertEqual(proc.returncode, test_cli.BAD_SCENE, proc.stderr)
        line = self.error_line(proc)
        self.assertNotIn("\x1b", line)
        self.assertIn("\\x1b[31m", line)
        # U+009B, the 8-bit CSI some terminals act on, is escaped too (its UTF-8 bytes C2 9B).
        path = self.write("csi.json", text.replace('"name": "tiny"',
                                                   '"bad\\u009b2J": 1, "name": "tiny"'))
        line = self.error_line(test_cli.bubblesim("validate", path))
        self.assertIn("bad\\xc2\\x9b2J", line)

    def test_a_number_too_large_for_a_double_is_pointed_at(self):
        base = tiny()
        text = test_cli.json.dumps(base)
        for key, value, pointer in (("gravity", "[0, 1e999]", "/gravity/1"),
                                    ("gravity", "[1e999, 0]", "/gravity/0")):
            with self.subTest(value=value):
                doc = text.replace('"name": "tiny"', '"%s": %s, "name": "tiny"' % (key, value))
                path = self.write("overflow.json", doc)
                self.assert_scene_fails(path, path + ": " + pointer, "number overflow")
        doc = test_cli.json.dumps(tiny(**{"domain/origin": [0.0, 0.0]}))
        doc = doc.replace('"origin": [0.0, 0.0]', '"origin": [1e999, 0.0]')
        path = self.write("origin.json", doc)
        self.assert_scene_fails(path, path + ": /domain/origin/0", "number overflow")

    def test_numbers_in_messages_are_readable(self):
        # A region smaller than a cell of a 1e-9 m domain: dx is printed as 6.25e-11.
        scene = tiny(**{"domain/size": [1e-9, 1e-9],
                        "regions/0/shape/center": [3e-10, 5e-10],
                        "regions/0/shape/radius": 1e-12})
        self.assert_scene_fails(scene, "/regions/0/shape", "dx = 6.25e-11")
        proc = test_cli.bubblesim("validate", self.write("small.json", scene))
        self.assertNotIn("0.000000", self.error_line(proc))

    def test_a_checkpoint_with_garbage_sizes_is_skipped_at_once(self):
        # Every size in a checkpoint is checked against the bytes present before anything is
        # allocated (core/sim/state_bytes.h): a scene-hash length of 2^63 is "truncated".
        scene = self.write("ck.json", tiny(**{"name": "ck", "time/frames": 3}))
        out = os.path.join(self.tmp, "out")
        proc = test_cli.bubblesim("run", scene, "--out", out, "--checkpoint-every", "1",
                                  "--frames", "1-2")
        self.assertEqual(proc.returncode, test_cli.OK, proc.stderr)
        newest = os.path.join(out, "checkpoints", "ckpt.0002.bin")
        with open(newest, "r+b") as f:
            f.seek(8)  # after the magic and the format version: the hash's length
            f.write(b"\xff" * 7 + b"\x7f")
        started = time.time()
        proc = test_cli.bubblesim("run", scene, "--out", out, "--resume", timeout=30)
        self.assertEqual(proc.returncode, test_cli.OK, proc.stderr)
        self.assertIn("ckpt.0002.bin", proc.stderr)
        self.assertIn("truncated", proc.stderr)
        self.assertIn("resuming after frame 1", proc.stdout)
        self.assertLess(time.time() - started, 20)

    def test_a_long_path_in_a_message_is_cut(self):
        path = os.path.join(self.tmp, "d" * 240, "s" * 200 + ".json")
        proc = test_cli.bubblesim("validate", path)
        self.assertEqual(proc.returncode, test_cli.NO_INPUT, proc.stderr)
        line = self.error_line(proc)
        self.assertLess(len(line), 260, line)
        self.assertIn("...", line)
        self.assertIn(self.tmp, line)  # the start of the path
        self.assertIn("sss.json: no such scene file", line)  # and its end


if __name__ == "__main__":
    sys.exit(test_cli.main())
