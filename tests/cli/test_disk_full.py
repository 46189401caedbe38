#!/usr/bin/python3
"""A disk that fills up during a run (issue #20): whatever write meets the full disk (the lock,
scene.resolved.json, the first report, a frame, the report after a frame, a checkpoint), the run
exits 73/74 with one line saying "no space left on device", the frames already written stay
readable, nothing temporary is left behind, and report.json is either absent (the run did not
start) or says how the run ended, never "running".

Each run gets a file system of its own: a 256 KiB tmpfs mounted in a private mount namespace
(`unshare --map-root-user --mount`, no root needed), filled to leave N pages free, for N from 0
up to what the whole run needs, page by page.

    /usr/bin/python3 tests/cli/test_disk_full.py <path/to/bubblesim> [unittest args]
"""
import json
import os
import shlex
import shutil
import subprocess
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import test_cli  # noqa: E402
from test_cli import CliTestCase, tiny  # noqa: E402

PAGE = 4096
TMPFS_PAGES = 64
FRAMES = 3


def can_mount_private_tmpfs(where):
    script = "mount -t tmpfs -o size=64k tmpfs %s" % shlex.quote(where)
    try:
        return subprocess.run(["unshare", "--map-root-user", "--mount", "sh", "-c", script],
                              capture_output=True, timeout=20).returncode == 0
    except (OSError, subprocess.TimeoutExpired):
        return False


class DiskFull(CliTestCase):
    def setUp(self):
        super().setUp()
        self.mount = os.path.join(self.tmp, "mnt")
        os.mkdir(self.mount)
        if not can_mount_private_tmpfs(self.mount):
            self.skipTest("needs unshare (util-linux) and unprivileged user namespaces to mount "
                          "a small tmpfs")
        # Frames of the surface only, a checkpoint after every frame.
        self.scene = self.write("scene.json", tiny(**{
            "time/frames": FRAMES,
            "output": {"grids": {"surface": True, "regions": False, "velocity": False}}}))

    def run_with_free_pages(self, free_pages):
        """Runs the scene into a tmpfs with `free_pages` free; returns (process, copy of the
        output folder or None)."""
        keep = os.path.join(self.tmp, "kept%d" % free_pages)
        out = os.path.join(self.mount, "run")
        filler = (TMPFS_PAGES - free_pages) * PAGE
        script = " && ".join([
            "mount -t tmpfs -o size=%dk tmpfs %s" % (TMPFS_PAGES * PAGE // 1024, shlex.quote(self.mount)),
            "fallocate -l %d %s/filler" % (filler, shlex.quote(self.mount)) if filler else "true",
            "{ %s run %s --out %s --checkpoint-every 1 2>%s/stderr; echo $? >%s/rc; }" % (
                shlex.quote(test_cli.BINARY), shlex.quote(self.scene), shlex.quote(out),
                shlex.quote(self.tmp), shlex.quote(self.tmp)),
            "{ [ ! -d %s ] || cp -a %s %s; }" % (shlex.quote(out), shlex.quote(out), shlex.quote(keep)),
        ])
        setup = subprocess.run(["unshare", "--map-root-user", "--mount", "sh", "-c", script],
                               capture_output=True, text=True, timeout=120)
        self.assertEqual(setup.returncode, 0, setup.stderr)
        with open(os.path.join(self.tmp, "rc")) as f:
            rc = int(f.read())
        with open(os.path.join(self.tmp, "stderr")) as f:
            stderr = f.read()
        return rc, stderr, (keep if os.path.isdir(keep) else None)

    def check_outcome(self, free_pages, rc, stderr, folder):
        where = "%d free pages: rc %d, %s" % (free_pages, rc, stderr)
        self.assertIn(rc, (test_cli.OK, 73, test_cli.IO_ERROR), where)
        status = None
        if folder:
            leftovers = [n for n in os.listdir(folder)
                         if n.startswith(".") and n != ".." and ".tmp." in n or
                         n in (".bubblesim.lock", ".bubblesim.reserve")]
            self.assertEqual(leftovers, [], where)
            for name in sorted(os.listdir(folder)):
                if name.endswith(".vdb"):
                    info = test_cli.bubblesim("info", os.path.join(folder, name))
                    self.assertEqual(info.returncode, test_cli.OK, where + info.stderr)
            report = os.path.join(folder, "report.json")
            if os.path.exists(report):
                with open(report) as f:
                    status = json.load(f)["status"]
                self.assertNotEqual(status, "running", where)
        if rc == test_cli.OK:
            self.assertEqual(status, "complete", where)
        else:
            lines = stderr.strip().splitlines()
            self.assertEqual(len(lines), 1, where)
            self.assertIn("no space left on device", lines[0], where)
            if status is not None:
                self.assertTrue(status.startswith("failed in frame "), where)
                self.assertIn("no space left on device", status, where)
        return status

    def test_every_write_that_meets_a_full_disk_is_reported(self):
        statuses = []
        for free_pages in range(0, TMPFS_PAGES + 1):
            with self.subTest(free_pages=free_pages):
                rc, stderr, folder = self.run_with_free_pages(free_pages)
                statuses.append(self.check_outcome(free_pages, rc, stderr, folder))
                if folder:
                    shutil.rmtree(folder)
                if rc == test_cli.OK:
                    break
        # The sweep met the start refused, failures in every frame and a complete run.
        self.assertIn(None, statuses)
        for frame in range(1, FRAMES + 1):
            self.assertTrue(any(s and s.startswith("failed in frame %d:" % frame) for s in statuses),
                            statuses)
        self.assertEqual(statuses[-1], "complete", statuses)
        # ... and each kind of write meeting the full disk: a frame, the report, a checkpoint.
        for what in ("writing the frame failed", "report.json: write failed",
                     ".bin: write failed"):
            self.assertTrue(any(s and what in s for s in statuses), (what, statuses))


if __name__ == "__main__":
    sys.exit(test_cli.main())
