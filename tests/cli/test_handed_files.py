#!/usr/bin/python3
"""Files handed over by a user or a pipeline (issue #20): what is not a regular file (a folder,
a FIFO, a link to /dev/zero) is named and refused at once wherever a file is read, a VDB file
is known by its magic number whatever its name, what a file holds is printed without terminal
escapes, and a checkpoint whose header is damaged is skipped like one whose payload is.

    /usr/bin/python3 tests/cli/test_handed_files.py <path/to/bubblesim> [unittest args]
"""
import os
import shutil
import struct
import sys
import time
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import test_cli  # noqa: E402  (the helpers and the tiny scene)
from test_cli import BAD_SCENE, CANNOT_CREATE, NO_INPUT, OK, CliTestCase, bubblesim, tiny  # noqa: E402


class HandedFiles(CliTestCase):
    def checkpointed_run(self):
        """A run of frames 1-2 with a checkpoint after each; (scene, folder)."""
        scene = self.write("ck.json", tiny(**{"name": "ck", "time/frames": 3}))
        out = os.path.join(self.tmp, "out")
        proc = bubblesim("run", scene, "--out", out, "--checkpoint-every", "1", "--frames", "1-2")
        self.assertEqual(proc.returncode, OK, proc.stderr)
        return scene, out

    def test_what_is_no_regular_file_in_a_checkpoints_place_is_skipped(self):
        # The 8370243 binary: a folder gave exit 70 "basic_filebuf::underflow", a link to
        # /dev/zero grew to 16.8 GB and ran minutes, a FIFO hung. A FIFO or a link is skipped
        # (a new checkpoint's rename replaces it); a folder, which no rename can replace, is
        # refused before anything is simulated.
        scene, run = self.checkpointed_run()
        for kind in ("folder", "fifo", "link to /dev/zero", "checkpoints a fifo"):
            with self.subTest(kind=kind):
                out = os.path.join(self.tmp, kind.replace(" ", "_").replace("/", "_"))
                shutil.copytree(run, out)
                newest = os.path.join(out, "checkpoints", "ckpt.0002.bin")
                os.remove(newest)
                if kind == "folder":
                    os.mkdir(newest)
                elif kind == "fifo":
                    os.mkfifo(newest)
                elif kind == "link to /dev/zero":
                    os.symlink("/dev/zero", newest)
                else:
                    shutil.rmtree(os.path.join(out, "checkpoints"))
                    os.mkfifo(os.path.join(out, "checkpoints"))
                before = sorted(os.listdir(out))
                started = time.monotonic()
                proc = bubblesim("run", scene, "--out", out, "--resume", "--frames", "1-2",
                                 "--checkpoint-every", "1", timeout=30)
                self.assertLess(time.monotonic() - started, 20)
                if kind in ("folder", "checkpoints a fifo"):
                    self.assertEqual(proc.returncode, CANNOT_CREATE, proc.stderr)
                    self.assertIn("checkpoint", self.error_line(proc))
                    self.assertEqual(sorted(os.listdir(out)), before)
                    continue
                self.assertEqual(proc.returncode, OK, proc.stderr)
                self.assertIn("ckpt.0002.bin", proc.stderr)
                self.assertIn("skipped", proc.stderr)
                self.assertIn("resuming after frame 1", proc.stdout)
                self.assertTrue(os.path.isfile(newest) and not os.path.islink(newest))

    def test_a_damaged_checkpoint_header_is_skipped_not_taken_for_another_scene(self):
        # A flipped byte in the scene hash made the resume refuse "the scene changed" (exit 65):
        # the checksum covers the header now, so the file is skipped as damaged.
        scene, out = self.checkpointed_run()
        newest = os.path.join(out, "checkpoints", "ckpt.0002.bin")
        with open(newest, "r+b") as f:
            f.seek(16)  # magic, version, the hash's length: the hash's first digit
            digit = f.read(1)
            f.seek(16)
            f.write(b"0" if digit != b"0" else b"1")
        proc = bubblesim("run", scene, "--out", out, "--resume")
        self.assertEqual(proc.returncode, OK, proc.stderr)
        self.assertIn("ckpt.0002.bin", proc.stderr)
        self.assertIn("checksum", proc.stderr)
        self.assertIn("resuming after frame 1", proc.stdout)
        # Nor does the damaged header make the folder another scene's for a fresh run.
        with open(newest, "r+b") as f:
            f.seek(16)
            digit = f.read(1)
            f.seek(16)
            f.write(b"0" if digit != b"0" else b"1")
        proc = bubblesim("run", scene, "--out", out, "--frames", "1-2")
        self.assertEqual(proc.returncode, OK, proc.stderr)

    def test_a_version_2_checkpoint_is_still_read(self):
        # Version 2's checksum covered the payload only; a job resumed with a newer build keeps
        # its checkpoints.
        scene, out = self.checkpointed_run()
        newest = os.path.join(out, "checkpoints", "ckpt.0002.bin")
        with open(newest, "rb") as f:
            data = bytearray(f.read())
        hash_length = struct.unpack_from("<Q", data, 8)[0]
        start = 16 + hash_length + 4 + 8 + 8  # the hash, the frame, the size, the checksum
        checksum = 0xcbf29ce484222325
        for byte in data[start:]:
            checksum = ((checksum ^ byte) * 0x100000001b3) & 0xFFFFFFFFFFFFFFFF
        struct.pack_into("<I", data, 4, 2)
        struct.pack_into("<Q", data, start - 8, checksum)
        with open(newest, "wb") as f:
            f.write(data)
        proc = bubblesim("run", scene, "--out", out, "--resume")
        self.assertEqual(proc.returncode, OK, proc.stderr)
        self.assertNotIn("skipped", proc.stderr)
        self.assertIn("resuming after frame 2", proc.stdout)

    def frame(self):
        out = os.path.join(self.tmp, "frames")
        scene = self.write("tiny.json", tiny(**{"time/frames": 1}))
        proc = bubblesim("run", scene, "--out", out)
        self.assertEqual(proc.returncode, OK, proc.stderr)
        return os.path.join(out, [f for f in os.listdir(out) if f.endswith(".vdb")][0])

    def test_info_knows_a_vdb_file_by_its_magic_number(self):
        # `x.VDB` and a frame without an extension were parsed as JSON (exit 65).
        frame = self.frame()
        for name in ("upper.VDB", "no_extension"):
            with self.subTest(name=name):
                path = os.path.join(self.tmp, name)
                shutil.copy(frame, path)
                proc = bubblesim("info", path)
                self.assertEqual(proc.returncode, OK, proc.stderr)
                self.assertIn("grids:", proc.stdout)

    def test_info_and_run_refuse_what_is_no_regular_file(self):
        # A FIFO hung `info` and `validate`; /dev/zero, read as a scene, grew to 1.6 GB.
        fifo = os.path.join(self.tmp, "pipe.json")
        os.mkfifo(fifo)
        for command, path in (("info", fifo), ("validate", fifo), ("info", "/dev/zero"),
                              ("run", fifo)):
            with self.subTest(command=command, path=path):
                started = time.monotonic()
                proc = bubblesim(command, path, timeout=20)
                self.assertLess(time.monotonic() - started, 10)
                self.assertEqual(proc.returncode, NO_INPUT, proc.stderr)
                self.assert_where(proc, path, "not a regular file")
        # A scene file too large to be a scene (a sparse 65 MiB file) is refused unread.
        huge = os.path.join(self.tmp, "huge.json")
        with open(huge, "wb") as f:
            f.truncate(65 << 20)
        proc = bubblesim("validate", huge, timeout=20)
        self.assertEqual(proc.returncode, BAD_SCENE, proc.stderr)
        self.assert_where(proc, huge, "more than the")

    def test_info_prints_what_a_file_holds_without_terminal_escapes(self):
        try:
            import pyopenvdb as vdb
        except ImportError:
            self.skipTest("pyopenvdb (Debian's python3-openvdb) is not installed")
        grid = vdb.FloatGrid()
        grid.name = "g\x1b[2Jrid"
        grid["note"] = "red \x1b[31m text\nsecond line"
        path = os.path.join(self.tmp, "escapes.vdb")
        vdb.write(path, grids=[grid])
        proc = bubblesim("info", path)
        self.assertEqual(proc.returncode, OK, proc.stderr)
        self.assertNotIn("\x1b", proc.stdout)
        self.assertIn("g\\x1b[2Jrid", proc.stdout)
        self.assertIn("red \\x1b[31m text\\x0asecond line", proc.stdout)


if __name__ == "__main__":
    sys.exit(test_cli.main())
