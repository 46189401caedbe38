#!/usr/bin/python3
"""One output folder, one scene, one run at a time (issue #20; docs/batch.md "The output folder"):
a refused resume writes nothing, another scene's folder is refused unless --force, a second run
on a folder in use is refused by its lock, killed runs' temporaries are cleaned up, and names or
paths that would write elsewhere are errors.

    /usr/bin/python3 tests/cli/test_output_folder.py <path/to/bubblesim> [unittest args]
"""
import json
import os
import socket
import subprocess
import sys
import time
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import test_cli  # noqa: E402  (the helpers and the tiny scene)
from test_cli import (BAD_SCENE, CANNOT_CREATE, NO_INPUT, OK, CliTestCase, bubblesim,  # noqa: E402
                      snapshot, tiny)

LOCK = ".bubblesim.lock"


class OutputFolder(CliTestCase):
    def run_ok(self, *args):
        proc = bubblesim("run", *args, "--threads", "1", "--backend", "cpu", timeout=120)
        self.assertEqual(proc.returncode, OK, "stdout:\n%s\nstderr:\n%s" % (proc.stdout, proc.stderr))
        return proc

    def scene(self, name, **changes):
        return self.write(name + ".json", tiny(**{"name": name, "output/prefix": name, **changes}))

    def test_a_refused_resume_writes_nothing(self):
        scene = self.scene("a", **{"time/frames": 4})
        out = os.path.join(self.tmp, "out")
        self.run_ok(scene, "--out", out, "--checkpoint-every", "2", "--frames", "1-3")
        before = snapshot(out)
        # The scene changed: exit 65, the folder (its resolved scene too) as it was.
        changed = self.scene("a", **{"time/frames": 4, "domain/resolution": 20})
        proc = bubblesim("run", changed, "--out", out, "--resume")
        self.assertEqual(proc.returncode, BAD_SCENE, proc.stderr)
        self.assertEqual(snapshot(out), before)
        # A checkpoint that is not there: exit 66, nothing written.
        proc = bubblesim("run", scene, "--out", out, "--resume-from", "3")
        self.assertEqual(proc.returncode, NO_INPUT, proc.stderr)
        self.assertEqual(snapshot(out), before)
        self.assertFalse(os.path.exists(os.path.join(out, LOCK)))

    def test_another_scenes_folder_is_refused_unless_force(self):
        first = self.scene("first", **{"time/frames": 5})
        out = os.path.join(self.tmp, "out")
        self.run_ok(first, "--out", out, "--checkpoint-every", "2")
        with open(os.path.join(out, "report.json")) as f:
            first_hash = json.load(f)["scene"]["hash"]
        before = snapshot(out)
        second = self.scene("second", **{"time/frames": 2})
        proc = bubblesim("run", second, "--out", out)
        self.assertEqual(proc.returncode, CANNOT_CREATE, proc.stderr)
        line = self.error_line(proc)
        self.assertIn(first_hash, line)
        self.assertIn("--force", line)
        self.assertEqual(snapshot(out), before, "a refused run changed the folder")
        # --force removes the other run's frames, report and checkpoints first.
        proc = self.run_ok(second, "--out", out, "--force")
        self.assertIn("removed", proc.stderr)
        names = sorted(n for n in os.listdir(out))
        self.assertEqual(names, ["report.json", "scene.resolved.json",
                                 "second.0001.vdb", "second.0002.vdb"])
        with open(os.path.join(out, "report.json")) as f:
            report = json.load(f)
        self.assertEqual(report["scene"]["name"], "second")
        self.assertEqual(len(report["frames"]), 2)
        # The same scene again is no other scene: it runs without --force.
        self.run_ok(second, "--out", out)

    def test_another_scenes_frames_are_found_without_its_report(self):
        # The frames and checkpoints name their scene themselves: with report.json damaged, or
        # with it and scene.resolved.json gone, another scene's run is still refused and --force
        # still removes all of it (the 8370243 binary kept frames 3-4 beside the new 1-2, and
        # with both files gone ran into the folder with exit 0).
        first = self.scene("first", **{"time/frames": 4})
        second = self.scene("second", **{"time/frames": 2})
        for damage in ("garbage report", "no report, no resolved scene"):
            with self.subTest(damage=damage):
                out = os.path.join(self.tmp, damage.replace(" ", "_").replace(",", ""))
                self.run_ok(first, "--out", out, "--checkpoint-every", "2")
                with open(os.path.join(out, "report.json")) as f:
                    first_hash = json.load(f)["scene"]["hash"]
                if damage == "garbage report":
                    with open(os.path.join(out, "report.json"), "wb") as f:
                        f.write(os.urandom(5000))
                else:
                    os.remove(os.path.join(out, "report.json"))
                    os.remove(os.path.join(out, "scene.resolved.json"))
                before = snapshot(out)
                proc = bubblesim("run", second, "--out", out)
                self.assertEqual(proc.returncode, CANNOT_CREATE, proc.stderr)
                self.assertIn(first_hash, self.error_line(proc))
                self.assertEqual(snapshot(out), before, "a refused run changed the folder")
                self.run_ok(second, "--out", out, "--force")
                self.assertEqual(sorted(os.listdir(out)),
                                 ["report.json", "scene.resolved.json",
                                  "second.0001.vdb", "second.0002.vdb"])

    def test_a_copied_in_resolved_scene_does_not_hide_the_frames(self):
        # scene.resolved.json replaced by this scene's own (or by '{}'), report.json gone: the
        # frames still name the other scene (a run went into the folder with exit 0).
        first = self.scene("first", **{"time/frames": 2})
        second = self.scene("second", **{"time/frames": 2})
        for resolved in ("second's", "{}"):
            with self.subTest(resolved=resolved):
                out = os.path.join(self.tmp, "out_" + str(len(resolved)))
                self.run_ok(first, "--out", out)
                with open(os.path.join(out, "report.json")) as f:
                    first_hash = json.load(f)["scene"]["hash"]
                os.remove(os.path.join(out, "report.json"))
                if resolved == "{}":
                    text = "{}"
                else:
                    other = os.path.join(self.tmp, "other")
                    self.run_ok(second, "--out", other)
                    with open(os.path.join(other, "scene.resolved.json")) as f:
                        text = f.read()
                with open(os.path.join(out, "scene.resolved.json"), "w") as f:
                    f.write(text)
                proc = bubblesim("run", second, "--out", out)
                self.assertEqual(proc.returncode, CANNOT_CREATE, proc.stderr)
                self.assertIn(first_hash, self.error_line(proc))

    def test_a_fifo_in_the_folder_does_not_block_a_run(self):
        # A FIFO as report.json or as the lock blocked `run` in open() until a signal.
        scene = self.scene("fi")
        out = os.path.join(self.tmp, "out")
        self.run_ok(scene, "--out", out)
        os.remove(os.path.join(out, "report.json"))
        os.mkfifo(os.path.join(out, "report.json"))
        proc = bubblesim("run", scene, "--out", out, "--threads", "1", timeout=30)
        self.assertEqual(proc.returncode, OK, proc.stderr)
        self.assertTrue(os.path.isfile(os.path.join(out, "report.json")))
        os.mkfifo(os.path.join(out, LOCK))
        proc = bubblesim("run", scene, "--out", out, timeout=30)
        self.assertEqual(proc.returncode, CANNOT_CREATE, proc.stderr)
        self.assertIn("names no run", self.error_line(proc))
        # A lock whose fields have the wrong types names no run either (it gave exit 70).
        os.remove(os.path.join(out, LOCK))
        with open(os.path.join(out, LOCK), "w") as f:
            json.dump({"pid": "x", "host": 5}, f)
        proc = bubblesim("run", scene, "--out", out, timeout=30)
        self.assertEqual(proc.returncode, CANNOT_CREATE, proc.stderr)
        self.assertIn("names no run", self.error_line(proc))
        os.remove(os.path.join(out, LOCK))
        # checkpoints/ as a plain file: refused, and the message says what is there.
        with open(os.path.join(out, "checkpoints"), "w") as f:
            f.write("x")
        proc = bubblesim("run", scene, "--out", out, timeout=30)
        self.assertEqual(proc.returncode, CANNOT_CREATE, proc.stderr)
        self.assertIn("checkpoints: is a file", self.error_line(proc))

    def test_only_a_runs_own_temporaries_are_removed(self):
        # .<file>.tmp.<pid> is what a run writes; a user's file that merely contains ".tmp."
        # stays.
        scene = self.scene("tm")
        out = os.path.join(self.tmp, "out")
        os.makedirs(out)
        kept = [".photos.tmp.bak", ".notes.tmp.txt", ".tm.0001.vdb.tmp.notapid"]
        for name in kept + [".tm.0001.vdb.tmp.4194303"]:
            with open(os.path.join(out, name), "w") as f:
                f.write("x")
        self.run_ok(scene, "--out", out)
        self.assertFalse(os.path.exists(os.path.join(out, ".tm.0001.vdb.tmp.4194303")))
        for name in kept:
            self.assertTrue(os.path.exists(os.path.join(out, name)), name)

    def test_a_second_run_on_a_folder_in_use_is_refused(self):
        slow = self.scene("slow", **{"domain/resolution": 96, "time/frames": 3})
        out = os.path.join(self.tmp, "out")
        first = subprocess.Popen([test_cli.BINARY, "run", slow, "--out", out, "--threads", "1",
                                  "--backend", "cpu"], stdout=subprocess.PIPE,
                                 stderr=subprocess.PIPE, text=True)
        lock = os.path.join(out, LOCK)
        deadline = time.time() + 30
        while not os.path.exists(lock) and time.time() < deadline and first.poll() is None:
            time.sleep(0.02)
        self.assertTrue(os.path.exists(lock), "the first run never took the lock")
        with open(lock) as f:
            held = json.load(f)
        self.assertEqual(held["pid"], first.pid)
        self.assertEqual(held["host"], socket.gethostname())
        proc = bubblesim("run", slow, "--out", out)
        self.assertEqual(proc.returncode, CANNOT_CREATE, proc.stderr)
        line = self.error_line(proc)
        self.assertIn("in use", line)
        self.assertIn(str(first.pid), line)
        _, err = first.communicate(timeout=300)
        self.assertEqual(first.returncode, OK, err)
        self.assertFalse(os.path.exists(lock), "the lock outlived its run")

    def test_a_stale_lock_and_stale_temporaries_are_removed(self):
        scene = self.scene("st")
        out = os.path.join(self.tmp, "out")
        os.makedirs(os.path.join(out, "checkpoints"))
        # A lock of a process that is gone (pid 2^22 - 1 exceeds the default pid_max), and what a
        # killed run leaves: temporaries of a frame and a checkpoint.
        with open(os.path.join(out, LOCK), "w") as f:
            json.dump({"pid": 4194303, "host": socket.gethostname(), "started": 0}, f)
        stale = [os.path.join(out, ".st.0001.vdb.tmp.4194303"),
                 os.path.join(out, "checkpoints", ".ckpt.0002.bin.tmp.4194303")]
        for path in stale:
            with open(path, "w") as f:
                f.write("partial")
        proc = self.run_ok(scene, "--out", out)
        self.assertIn("stale lock", proc.stderr)
        for path in stale:
            self.assertFalse(os.path.exists(path), path)
        self.assertFalse(os.path.exists(os.path.join(out, LOCK)))
        # A lock held on another host cannot be checked: refused, and the message says what to do.
        with open(os.path.join(out, LOCK), "w") as f:
            json.dump({"pid": 1, "host": "elsewhere.example", "started": 0}, f)
        proc = bubblesim("run", scene, "--out", out)
        self.assertEqual(proc.returncode, CANNOT_CREATE, proc.stderr)
        self.assertIn("elsewhere.example", self.error_line(proc))
        self.assertIn("remove the lock file", self.error_line(proc))

    def test_names_and_paths_that_write_elsewhere_are_errors(self):
        for name in (".", ".."):
            with self.subTest(name=name):
                scene = tiny(**{"name": name})
                self.assert_scene_fails(scene, "/name", "names a folder")
        scene = self.scene("empty")
        cwd_before = snapshot(self.tmp)
        proc = bubblesim("run", scene, "--out", "", cwd=self.tmp)
        self.assertNotEqual(proc.returncode, OK)
        self.assertIn("--out", proc.stderr)
        self.assertIn("must not be empty", proc.stderr)
        self.assertEqual(snapshot(self.tmp), cwd_before)


if __name__ == "__main__":
    sys.exit(test_cli.main())
