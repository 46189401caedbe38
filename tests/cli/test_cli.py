#!/usr/bin/python3
"""bubblesim's command line on bad and good input: exit codes, where errors point, and what
is (not) left on disk.

    /usr/bin/python3 tests/cli/test_cli.py <path/to/bubblesim> [unittest args]

Every bad-input case checks (i) the exit code, (ii) that stderr names the place (a JSON pointer
in the <where> slot of "bubblesim: error: <where>: <what>", the line and column of a JSON syntax
error, or the path), and (iii) that the --out folder is neither created nor touched: each case
runs once with --out naming a folder that does not exist and once with --out naming a folder
that holds a sentinel file.

Exit codes (apps/bubblesim/exit_codes.h): 0 ok, 64 an option contradicting the scene or the
sweep (--frames, --task-index, SLURM_* variables, --max-memory), 65 bad scene, 66 missing input, 69 --backend cuda unusable, 73 cannot create output, 74 I/O error,
75 stopped by a signal; CLI11's own usage errors are 100+.

Needs /usr/bin/python3 with pyopenvdb (Debian's python3-openvdb) for the SIGTERM case.
"""
import copy
import json
import os
import random
import signal
import subprocess
import sys
import tempfile
import time
import unittest

try:
    import pyopenvdb as vdb
except ImportError:  # reported by the test that needs it
    vdb = None

BINARY = None  # set from argv[1]
REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

OK, USAGE, BAD_SCENE, NO_INPUT, UNAVAILABLE, CANNOT_CREATE, IO_ERROR, STOPPED = (
    0, 64, 65, 66, 69, 73, 74, 75)

# A tiny valid 2D scene: a gas bubble in a liquid ambient, 16x16 cells, 3 frames.
TINY = {
    "name": "tiny",
    "dimension": 2,
    "domain": {"size": [1.0, 1.0], "resolution": 16},
    "time": {"fps": 24, "frames": 3},
    "phases": {
        "water": {"kind": "liquid", "density": 1000, "viscosity": 0},
        "air": {"kind": "gas", "density": 1.2},
    },
    "ambient": {"name": "pool", "phase": "water"},
    "regions": [
        {"name": "bub", "phase": "air",
         "shape": {"type": "circle", "center": [0.3, 0.5], "radius": 0.15}},
    ],
    "output": {"prefix": "tinyp"},
    "method": {"advection": "semi_lagrangian"},
}

FRAME_KEYS = {"frame", "time", "wall_s", "substeps", "dt_limit", "stages", "diagnostics", "regions",
              "events", "memory", "file", "bytes"}
MEMORY_KEYS = {"host_resident_bytes", "host_peak_bytes", "device_bytes", "interface_bytes",
               "particle_bytes"}

# The batch variables bubblesim reads; the tests set them explicitly, never inherit them.
SLURM_VARIABLES = ("SLURM_ARRAY_TASK_ID", "SLURM_CPUS_PER_TASK")


def bubblesim(*args, timeout=60, cwd=None, env=None):
    full_env = None
    if env is not None:
        full_env = dict(os.environ)
        full_env.update(env)
    return subprocess.run([BINARY, *args], capture_output=True, text=True, timeout=timeout,
                          cwd=cwd, env=full_env)


def snapshot(folder):
    """Names, sizes and contents of everything under folder (hidden files included)."""
    state = {}
    for root, dirs, files in os.walk(folder):
        for name in dirs + files:
            path = os.path.join(root, name)
            rel = os.path.relpath(path, folder)
            if os.path.isdir(path):
                state[rel + "/"] = None
            else:
                with open(path, "rb") as f:
                    state[rel] = f.read()
    return state


DELETE = object()  # tiny(**{"key": DELETE}) removes the key


def tiny(**changes):
    """TINY with changes given as pointer-ish paths: tiny(**{"time/frames": 2})."""
    scene = copy.deepcopy(TINY)
    for path, value in changes.items():
        node = scene
        keys = path.split("/")
        for k in keys[:-1]:
            node = node[int(k)] if isinstance(node, list) else node[k]
        last = keys[-1]
        if isinstance(node, list):
            node[int(last)] = value
        elif value is DELETE:
            del node[last]
        else:
            node[last] = value
    return scene



class CliTestCase(unittest.TestCase):
    def setUp(self):
        self._tmp = tempfile.TemporaryDirectory(prefix="bubblesim-cli-")
        self.tmp = self._tmp.name

    def tearDown(self):
        self._tmp.cleanup()

    def write(self, name, content):
        path = os.path.join(self.tmp, name)
        with open(path, "w") as f:
            f.write(content if isinstance(content, str) else json.dumps(content, indent=2))
        return path

    def error_line(self, proc):
        lines = [l for l in proc.stderr.splitlines() if l.startswith("bubblesim: error: ")]
        self.assertTrue(lines, "no 'bubblesim: error: ' line on stderr:\n" + proc.stderr)
        return lines[0]

    def assert_where(self, proc, where, *what):
        """stderr holds "bubblesim: error: <where>: <what>" with each of `what` in it."""
        line = self.error_line(proc)
        self.assertTrue(line.startswith("bubblesim: error: " + where + ": "),
                        "expected the error to point at %r, got:\n%s" % (where, line))
        for w in what:
            self.assertIn(w, line, "error line lacks %r:\n%s" % (w, line))

    def assert_where_within(self, proc, pointer):
        """stderr's <where> is `pointer` or one of its parents (e.g. /nope for /nope/x)."""
        line = self.error_line(proc)
        rest = line[len("bubblesim: error: "):]
        tokens = pointer.split("/")
        accepted = ["/".join(tokens[:n]) for n in range(len(tokens), 1, -1)]
        self.assertTrue(any(rest.startswith(w + ": ") for w in accepted),
                        "expected the error to point at %s (or a parent), got:\n%s"
                        % (pointer, line))

    def assert_run_fails(self, args, code, where, *what, env=None):
        """Runs `bubblesim run ARGS --out X` with X absent, then X holding a sentinel file.

        Returns the first CompletedProcess."""
        fresh = os.path.join(self.tmp, "out_fresh")
        proc = bubblesim("run", *args, "--out", fresh, env=env)
        self.assertEqual(proc.returncode, code,
                         "exit code: stdout:\n%s\nstderr:\n%s" % (proc.stdout, proc.stderr))
        if where is not None:  # None: the caller checks the place itself
            self.assert_where(proc, where, *what)
        self.assertFalse(os.path.lexists(fresh), "--out folder was created by a failing run")
        self.assertNotIn("frame ", proc.stdout)

        kept = os.path.join(self.tmp, "out_kept")
        os.makedirs(kept, exist_ok=True)
        with open(os.path.join(kept, "sentinel.txt"), "w") as f:
            f.write("do not touch\n")
        before = snapshot(kept)
        mtime = os.stat(kept).st_mtime_ns
        proc2 = bubblesim("run", *args, "--out", kept, env=env)
        self.assertEqual(proc2.returncode, code, proc2.stderr)
        self.assertEqual(self.error_line(proc2), self.error_line(proc))
        self.assertEqual(snapshot(kept), before, "a failing run changed the --out folder")
        self.assertEqual(os.stat(kept).st_mtime_ns, mtime)
        return proc

    def assert_scene_fails(self, scene, where, *what, code=BAD_SCENE, set_args=()):
        """A bad scene fails the same way in `validate` and in `run` (with nothing written)."""
        path = scene if isinstance(scene, str) and os.path.exists(scene) else \
            self.write("scene.json", scene)
        extra = ["--set", *set_args] if set_args else []
        proc = bubblesim("validate", path, *extra)
        self.assertEqual(proc.returncode, code,
                         "validate exit code: stdout:\n%s\nstderr:\n%s"
                         % (proc.stdout, proc.stderr))
        self.assert_where(proc, where, *what)
        self.assertNotIn("is a valid scene", proc.stdout)
        self.assert_run_fails([path, *extra], code, where, *what)


class BadScenes(CliTestCase):
    def test_json_syntax_error_names_line_and_column(self):
        # Line 3, column 13 is the '@'.
        path = self.write("syntax.json", '{\n  "dimension": 2,\n  "domain": @\n}\n')
        self.assert_scene_fails(path, path, "line 3, column 13")
        # A trailing comma: the '}' at line 3, column 29.
        path = self.write("comma.json", '{\n  "dimension": 2,\n  "domain": {"size": [1, 1],}\n}\n')
        self.assert_scene_fails(path, path, "line 3, column 29")
        path = self.write("empty.json", "")
        self.assert_scene_fails(path, path, "line 1, column 1")

    def test_wrong_type(self):
        self.assert_scene_fails(tiny(**{"domain/size": ["1.0", 1.0]}), "/domain/size/0",
                                "must be a number", "string")
        self.assert_scene_fails(tiny(**{"time/frames": 2.5}), "/time/frames", "integer")
        self.assert_scene_fails(tiny(**{"output/grids": {"surface": "yes"}}),
                                "/output/grids/surface", "true or false")
        self.assert_scene_fails(tiny(domain=[1, 2]), "/domain", "must be an object")
        self.assert_scene_fails([TINY], "/", "must be an object")

    def test_missing_required_key(self):
        self.assert_scene_fails(tiny(dimension=DELETE), "/", 'missing required key "dimension"')
        self.assert_scene_fails(tiny(**{"phases/air/density": DELETE}), "/phases/air",
                                'missing required key "density"')

    def test_unknown_key_did_you_mean(self):
        # Only "radus": the required "radius" is missing, and the message points at the typo.
        shape = {"type": "circle", "center": [0.3, 0.5], "radus": 0.15}
        self.assert_scene_fails(tiny(**{"regions/0/shape": shape}), "/regions/0/shape",
                                '"radius"', '"radus"')
        # "radus" beside "radius": an unknown key with a suggestion.
        shape = {"type": "circle", "center": [0.3, 0.5], "radius": 0.15, "radus": 0.1}
        self.assert_scene_fails(tiny(**{"regions/0/shape": shape}), "/regions/0/shape/radus",
                                'unknown key "radus"', 'did you mean "radius"')
        self.assert_scene_fails(tiny(gravty=[0, -9.81]), "/gravty", 'unknown key "gravty"',
                                'did you mean "gravity"')
        self.assert_scene_fails(tiny(**{"time/fsp": 30}), "/time/fsp", 'did you mean "fps"')

    def test_out_of_range(self):
        self.assert_scene_fails(tiny(**{"phases/air/density": -1.2}), "/phases/air/density",
                                "must be within [1e-06, 1e+08]")
        self.assert_scene_fails(tiny(**{"time/cfl": 5}), "/time/cfl", "within [0.01, 2]")
        self.assert_scene_fails(tiny(**{"time/frames": 0}), "/time/frames", ">= 1")
        self.assert_scene_fails(tiny(dimension=4), "/dimension", "2 or 3")
        self.assert_scene_fails(tiny(**{"domain/resolution": 0}), "/domain/resolution", ">= 1")
        self.assert_scene_fails(tiny(**{"regions/0/shape/radius": -0.1}),
                                "/regions/0/shape/radius", "> 0")

    def test_number_overflow_is_a_bad_scene(self):
        # 1e999 is valid JSON syntax but no double: a bad scene (65) that names the file, not
        # an internal error (70).
        text = json.dumps(TINY, indent=2).replace('"fps": 24', '"fps": 1e999')
        path = self.write("overflow.json", text)
        self.assert_scene_fails(path, path)

    def test_set_number_overflow_is_a_bad_scene(self):
        # The same through --set: 65, and the message names the pointer that was set.
        scene = self.write("tiny.json", TINY)
        proc = bubblesim("validate", scene, "--set", "/time/fps=1e999")
        self.assertEqual(proc.returncode, BAD_SCENE, proc.stderr)
        self.assertIn("/time/fps", self.error_line(proc))
        proc = self.assert_run_fails([scene, "--set", "/time/fps=1e999"], BAD_SCENE, None)
        self.assertIn("/time/fps", self.error_line(proc))

    def test_misspelled_enum_did_you_mean(self):
        self.assert_scene_fails(tiny(method={"tracker": "mlsl"}), "/method/tracker",
                                'unknown value "mlsl"', 'did you mean "mlsls"')
        self.assert_scene_fails(tiny(**{"phases/air/kind": "gass"}), "/phases/air/kind",
                                'did you mean "gas"')

    def test_unknown_phase(self):
        self.assert_scene_fails(tiny(**{"regions/0/phase": "vapour"}), "/regions/0/phase",
                                '"vapour"')
        self.assert_scene_fails(tiny(**{"ambient/phase": "watr"}), "/ambient/phase",
                                '"watr"', 'did you mean "water"')

    def test_duplicate_region_names(self):
        second = {"name": "bub", "phase": "air",
                  "shape": {"type": "circle", "center": [0.75, 0.5], "radius": 0.1}}
        self.assert_scene_fails(tiny(regions=TINY["regions"] + [second]), "/regions/1/name",
                                '"bub"', "twice")
        # The ambient region's name counts too.
        self.assert_scene_fails(tiny(**{"regions/0/name": "pool"}), "/regions/0/name", '"pool"')

    def test_non_cubic_cells(self):
        self.assert_scene_fails(tiny(**{"domain/resolution": [16, 20]}), "/domain/resolution/1",
                                "cubic")
        self.assert_scene_fails(tiny(**{"domain/size": [1.0, 0.7]}), "/domain/resolution",
                                "whole number of cells")

    def test_overlapping_regions_names_both(self):
        second = {"name": "other", "phase": "air",
                  "shape": {"type": "circle", "center": [0.4, 0.5], "radius": 0.15}}
        proc = self.assert_run_fails(
            [self.write("overlap.json", tiny(regions=TINY["regions"] + [second]))],
            BAD_SCENE, "/regions/1/shape", '"other"', '"bub"', "overlap")
        self.assertIn("/regions/0", self.error_line(proc))
        proc = bubblesim("validate", os.path.join(self.tmp, "overlap.json"))
        self.assertEqual(proc.returncode, BAD_SCENE)
        self.assert_where(proc, "/regions/1/shape", '"other"', '"bub"')

    def test_region_outside_domain(self):
        self.assert_scene_fails(tiny(**{"regions/0/shape/center": [5.0, 5.0]}),
                                "/regions/0/shape", '"bub"', "outside the domain")

    def test_bad_velocity_expression_names_the_pointer(self):
        # muparser's message, after the pointer of the expression.
        self.assert_scene_fails(tiny(velocity={"prescribed": {"x": "sin(2*pi*q)"}}),
                                "/velocity/prescribed/x", '"q"', "Unexpected token")
        self.assert_scene_fails(tiny(velocity={"prescribed": {"y": "cos(pi*y"}}),
                                "/velocity/prescribed/y", '"cos(pi*y"')
        # Not finite at the domain centre (0.5, 0.5) at t = 0.
        self.assert_scene_fails(tiny(velocity={"initial": {"x": "1/(x-0.5)"}}),
                                "/velocity/initial/x", "inf", "domain centre")
        self.assert_scene_fails(tiny(velocity={"prescribed": {"x": "1", "z": "0"}}),
                                "/velocity/prescribed/z", "2D")
        self.assert_scene_fails(tiny(velocity={"prescribed": {"x": "1"}, "initial": {"y": "1"}}),
                                "/velocity/initial", "not both")
        # Through --set: a value that is not JSON is the expression string itself.
        self.assert_scene_fails(tiny(), "/velocity/prescribed/x", "sin(",
                                set_args=["/velocity/prescribed/x=sin("])

    def test_block_not_supported_yet(self):
        self.assert_scene_fails(tiny(events=[{"frame": 1, "merge": ["bub", "nope"]}]),
                                "/events/0/merge/1", "names no region")
        self.assert_scene_fails(tiny(events=[{"frame": 9, "merge": ["bub", "pool"]}]),
                                "/events/0/frame", "past the run's last frame")
        self.assert_scene_fails(tiny(interfacial_flow={"thickness": 0}), "/interfacial_flow/thickness",
                                "must be within (0, 1]")
        self.assert_scene_fails(tiny(**{"output/grids": {"particles": True},
                                        "method/tracker": "levelset"}),
                                "/output/grids/particles", "levelset tracker has no particles")


class BadInvocations(CliTestCase):
    def test_missing_scene_file(self):
        path = os.path.join(self.tmp, "no_such_scene.json")
        proc = bubblesim("validate", path)
        self.assertEqual(proc.returncode, NO_INPUT)
        self.assert_where(proc, path)
        self.assert_run_fails([path], NO_INPUT, path)
        folder = os.path.join(self.tmp, "a_folder.json")
        os.mkdir(folder)
        self.assert_run_fails([folder], NO_INPUT, folder)

    def test_set_bad_pointer(self):
        scene = self.write("tiny.json", TINY)
        # A pointer into nothing: the error names the pointer or the parent that is missing.
        for assignment, pointer in [("/nope/x=1", "/nope/x"),
                                    ("/regions/5/name=x", "/regions/5/name"),
                                    ("/regions/7=1", "/regions/7"),
                                    ("/regions/x=1", "/regions/x")]:
            with self.subTest(assignment=assignment):
                proc = bubblesim("validate", scene, "--set", assignment)
                self.assertEqual(proc.returncode, BAD_SCENE, proc.stderr)
                self.assert_where_within(proc, pointer)
                proc = self.assert_run_fails([scene, "--set", assignment], BAD_SCENE, None)
                self.assert_where_within(proc, pointer)
        # Not a pointer at all, or no value.
        for assignment, where, what in [
                ("/a~2b=1", "/a~2b", "JSON pointer"),
                ("time/frames=2", "--set time/frames=2", "/json/pointer=value"),
                ("/time/frames", "--set /time/frames", "/json/pointer=value")]:
            with self.subTest(assignment=assignment):
                proc = bubblesim("validate", scene, "--set", assignment)
                self.assertEqual(proc.returncode, BAD_SCENE, proc.stderr)
                self.assert_where(proc, where, what)
                self.assert_run_fails([scene, "--set", assignment], BAD_SCENE, where, what)

    def test_set_creates_misspelled_key(self):
        scene = self.write("tiny.json", TINY)
        for assignment, where, near in [("/gravty=[0,-1]", "/gravty", "gravity"),
                                        ("/time/fsp=30", "/time/fsp", "fps"),
                                        ("/domain/sizee=1", "/domain/sizee", "size")]:
            with self.subTest(assignment=assignment):
                proc = bubblesim("validate", scene, "--set", assignment)
                self.assertEqual(proc.returncode, BAD_SCENE, proc.stderr)
                self.assert_where(proc, where, 'did you mean "%s"' % near)
                self.assert_run_fails([scene, "--set", assignment], BAD_SCENE, where,
                                      'did you mean "%s"' % near)
        # A --set value of the wrong type points at the pointer it set.
        self.assert_run_fails([scene, "--set", "/time/frames=many"], BAD_SCENE, "/time/frames",
                              "integer")

    def test_frames_beyond_scene(self):
        scene = self.write("tiny.json", TINY)
        self.assert_run_fails([scene, "--frames", "5"], USAGE, "--frames 5", "3 frames")
        self.assert_run_fails([scene, "--frames", "2-9"], USAGE, "--frames 2-9", "3 frames")
        self.assert_run_fails([scene, "--frames", "3-2"], USAGE, "--frames 3-2")
        self.assert_run_fails([scene, "--frames", "0"], USAGE, "--frames 0")
        self.assert_run_fails([scene, "--frames", "two"], USAGE, "--frames two")

    def test_unwritable_output(self):
        # Tests run as root, so chmod would not stop the write: put --out below a regular file.
        scene = self.write("tiny.json", TINY)
        blocker = self.write("plain_file", "not a folder\n")
        for out in (os.path.join(blocker, "out"), os.path.join(blocker, "a", "b")):
            with self.subTest(out=out):
                proc = bubblesim("run", scene, "--out", out)
                self.assertEqual(proc.returncode, CANNOT_CREATE, proc.stderr)
                self.assert_where(proc, out, blocker)
                with open(blocker) as f:
                    self.assertEqual(f.read(), "not a folder\n")
        self.assertEqual(sorted(os.listdir(self.tmp)), ["plain_file", "tiny.json"])

    def test_backend_cuda_without_gpu(self):
        scene = self.write("tiny.json", TINY)
        out = os.path.join(self.tmp, "cuda_out")
        proc = bubblesim("run", scene, "--backend", "cuda", "--out", out)
        if proc.returncode == OK and "backend cuda" in proc.stdout:
            self.skipTest("this machine has a usable GPU: --backend cuda ran")
        self.assertEqual(proc.returncode, UNAVAILABLE,
                         "stdout:\n%s\nstderr:\n%s" % (proc.stdout, proc.stderr))
        self.assert_where(proc, "--backend cuda")
        self.assertFalse(os.path.lexists(out))
        self.assert_run_fails([scene, "--backend", "cuda"], UNAVAILABLE, "--backend cuda")

    def test_info_missing_file(self):
        for name in ("missing.vdb", "missing.json"):
            with self.subTest(name=name):
                path = os.path.join(self.tmp, name)
                proc = bubblesim("info", path)
                self.assertEqual(proc.returncode, NO_INPUT, proc.stderr)
                self.assert_where(proc, path)

    def test_info_not_a_vdb_file(self):
        path = self.write("junk.vdb", "this is not an OpenVDB file\n")
        proc = bubblesim("info", path)
        self.assertEqual(proc.returncode, IO_ERROR, proc.stderr)
        self.assert_where(proc, path, "OpenVDB")
        with open(path) as f:
            self.assertEqual(f.read(), "this is not an OpenVDB file\n")

    def test_info_refuses_damaged_frames_at_once(self):
        """A truncated, emptied, header-only or garbage-tailed frame (render pipelines pass files
        around) gives one line and exit 74 within seconds, naming the file; OpenVDB alone hung
        on some of these and grew to gigabytes on a garbage tail."""
        out = os.path.join(self.tmp, "frames")
        scene = self.write("tiny.json", tiny(**{"time/frames": 1}))
        proc = bubblesim("run", scene, "--out", out)
        self.assertEqual(proc.returncode, OK, proc.stderr)
        frame = [f for f in os.listdir(out) if f.endswith(".vdb")][0]
        with open(os.path.join(out, frame), "rb") as f:
            good = f.read()
        self.assertEqual(bubblesim("info", os.path.join(out, frame)).returncode, OK)
        rng = random.Random(7)
        garbage = bytes(rng.getrandbits(8) for _ in range(1 << 16))
        cases = {"empty": b"", "header_only": good[:20], "first_500_bytes": good[:500],
                 "last_10_bytes_missing": good[:-10], "garbage_after_200_bytes": good[:200] + garbage,
                 "garbage": garbage}
        for name, data in cases.items():
            with self.subTest(case=name):
                path = os.path.join(self.tmp, name + ".vdb")
                with open(path, "wb") as f:
                    f.write(data)
                start = time.monotonic()
                proc = bubblesim("info", path, timeout=20)
                self.assertLess(time.monotonic() - start, 10.0)
                self.assertEqual(proc.returncode, IO_ERROR, proc.stdout + proc.stderr)
                self.assert_where(proc, path, "not a readable OpenVDB file")
                self.assertEqual(len(proc.stderr.strip().splitlines()), 1, proc.stderr)
                self.assertLess(len(proc.stderr), 400, proc.stderr)

    def test_info_refuses_what_the_fuzzer_found(self):
        """Damaged frames that crashed OpenVDB (a heap overflow), made it loop for a minute or
        size a 1.6 GB string (tests/fuzz/vdb_findings/README.md): one line, exit 74, seconds."""
        findings = os.path.join(REPO, "tests", "fuzz", "vdb_findings")
        names = sorted(f for f in os.listdir(findings) if f.endswith(".vdb"))
        self.assertEqual(len(names), 3, names)
        for name in names:
            with self.subTest(file=name):
                path = os.path.join(findings, name)
                start = time.monotonic()
                proc = bubblesim("info", path, timeout=30)
                self.assertLess(time.monotonic() - start, 10.0)
                self.assertEqual(proc.returncode, IO_ERROR, proc.stdout + proc.stderr)
                self.assert_where(proc, path, "not a readable OpenVDB file")
                self.assertEqual(proc.stdout, "")
                self.assertEqual(len(proc.stderr.strip().splitlines()), 1, proc.stderr)

    def test_usage_errors_are_cli11_codes(self):
        scene = self.write("tiny.json", TINY)
        for args in ([], ["frobnicate"], ["run", scene, "--backend", "gpu"],
                     ["run", scene, "--threads", "-1"], ["info"]):
            with self.subTest(args=args):
                proc = bubblesim(*args)
                self.assertGreaterEqual(proc.returncode, 100, proc.stderr)
        self.assertEqual(sorted(os.listdir(self.tmp)), ["tiny.json"])


class GoodPaths(CliTestCase):
    def test_version_and_help(self):
        proc = bubblesim("--version")
        self.assertEqual(proc.returncode, OK, proc.stderr)
        self.assertRegex(proc.stdout.strip(), r"^bubblesim \d+\.\d+\.\d+")
        proc = bubblesim("--help")
        self.assertEqual(proc.returncode, OK, proc.stderr)
        for word in ("run", "validate", "info"):
            self.assertIn(word, proc.stdout)
        for sub in ("run", "validate", "info"):
            proc = bubblesim(sub, "--help")
            self.assertEqual(proc.returncode, OK, proc.stderr)

    def test_validate_default_scene(self):
        proc = bubblesim("validate", cwd=self.tmp)
        self.assertEqual(proc.returncode, OK, proc.stderr)
        self.assertIn("regions", proc.stdout)
        self.assertEqual(os.listdir(self.tmp), [], "validate wrote files")
        config = os.path.join(REPO, "configs", "default.json")
        if os.path.exists(config):
            proc = bubblesim("validate", config)
            self.assertEqual(proc.returncode, OK, proc.stderr)
            self.assertIn("regions", proc.stdout)

    def test_validate_notes_liquid_regions_that_do_not_merge(self):
        """A drop above a bath of the same liquid with /method/topology/merge_liquids off:
        validate says that they keep their interface where they meet; with the rule on (the
        default), or with one liquid region, it says nothing."""
        scene = tiny(ambient={"name": "room", "phase": "air"}, regions=[
            {"name": "drop", "phase": "water",
             "shape": {"type": "circle", "center": [0.5, 0.7], "radius": 0.1}},
            {"name": "bath", "phase": "water",
             "shape": {"type": "halfspace", "point": [0, 0.3], "normal": [0, 1]}}])
        proc = bubblesim("validate", self.write("drop.json", scene))
        self.assertEqual(proc.returncode, OK, proc.stderr)
        self.assertNotIn("NOTE", proc.stdout)
        proc = bubblesim("validate", self.write("drop.json", scene),
                         "--set", "/method/topology/merge_liquids=false")
        self.assertEqual(proc.returncode, OK, proc.stderr)
        self.assertIn('NOTE: liquid "water" fills 2 regions (drop, bath): where they meet they '
                      "keep their interface, since /method/topology/merge_liquids is false",
                      proc.stdout)
        proc = bubblesim("validate", self.write("tiny.json", TINY))
        self.assertNotIn("NOTE", proc.stdout)

    def test_run_tiny_scene_frames_2_3(self):
        scene = self.write("tiny.json", TINY)
        out = os.path.join(self.tmp, "out")
        proc = bubblesim("run", scene, "--out", out, "--frames", "2-3", "--backend", "cpu")
        self.assertEqual(proc.returncode, OK, proc.stderr)
        names = sorted(os.listdir(out))
        self.assertEqual(names, ["report.json", "scene.resolved.json", "tinyp.0002.vdb",
                                 "tinyp.0003.vdb"])
        self.assertFalse([n for n in names if n.startswith(".")], "hidden temp files left")
        with open(os.path.join(out, "report.json")) as f:
            report = json.load(f)
        self.assertEqual(report["status"], "complete")
        self.assertEqual(report["scene"]["name"], "tiny")
        frames = report["frames"]
        self.assertEqual([r["frame"] for r in frames], [1, 2, 3])
        for row in frames:
            self.assertEqual(set(row), FRAME_KEYS)
            self.assertAlmostEqual(row["time"], row["frame"] / 24.0, places=12)
            self.assertGreaterEqual(row["substeps"], 1)
            self.assertEqual([r["name"] for r in row["regions"]], ["pool", "bub"])
            memory = row["memory"]
            self.assertEqual(set(memory), MEMORY_KEYS)
            self.assertGreater(memory["host_peak_bytes"], 1 << 20)  # at least the binary itself
            self.assertGreaterEqual(memory["host_peak_bytes"], memory["host_resident_bytes"])
            self.assertEqual(memory["device_bytes"], 0)  # --backend cpu
            self.assertGreater(memory["particle_bytes"], 0)  # the default tracker, mlsls
            # Regional level sets over bounding boxes, plus chi_G and phi_G: 16x16 cells, 4 B each.
            self.assertGreater(memory["interface_bytes"], 2 * 16 * 16 * 4)
        self.assertIsNone(frames[0]["file"])
        self.assertTrue(frames[1]["file"].endswith("tinyp.0002.vdb"))
        self.assertTrue(frames[2]["file"].endswith("tinyp.0003.vdb"))
        with open(os.path.join(out, "scene.resolved.json")) as f:
            resolved = json.load(f)
        self.assertEqual(resolved["method"]["tracker"], "mlsls")
        self.assertEqual(resolved["method"]["advection"], "semi_lagrangian")
        self.assertEqual(resolved["time"]["cfl"], 1.0)
        self.assertEqual(resolved["time"]["max_substeps"], 64)
        self.assertEqual(resolved["domain"]["origin"], [0.0, 0.0])
        self.assertEqual(resolved["domain"]["resolution"], [16, 16])
        self.assertEqual(resolved["output"]["grids"]["surface"], True)
        self.assertEqual(resolved["phases"]["air"]["viscosity"], 0.0)
        self.assertIn("x-", resolved["boundary"])
        # The resolved scene is itself a valid scene with the same hash.
        again = bubblesim("validate", os.path.join(out, "scene.resolved.json"))
        self.assertEqual(again.returncode, OK, again.stderr)
        self.assertIn(report["scene"]["hash"], again.stdout)

    def run_report(self, scene, *extra):
        out = os.path.join(self.tmp, "out_" + scene["name"])
        proc = bubblesim("run", self.write(scene["name"] + ".json", scene), "--out", out,
                         "--backend", "cpu", *extra)
        self.assertEqual(proc.returncode, OK, proc.stderr)
        with open(os.path.join(out, "report.json")) as f:
            return proc, json.load(f)

    def test_optional_stages_cost_nothing_when_not_needed(self):
        """Model only what a scene requires (issue #5): without viscosity or surface tension the
        viscosity and curvature stages are never built, so they have no time in the report."""
        lean = tiny(name="lean")
        full = tiny(name="full", surface_tension=0.07,
                    phases={"water": {"kind": "liquid", "density": 1000, "viscosity": 1e-3},
                            "air": {"kind": "gas", "density": 1.2, "viscosity": 1.8e-5}})
        proc, report = self.run_report(lean, "--frames", "1")
        self.assertIn("stages: advect_interfaces particle_to_grid grid_to_particle advect_velocity "
                      "projection\n", proc.stdout)
        self.assertEqual(set(report["frames"][0]["stages"]),
                         {"advect_interfaces", "particle_to_grid", "grid_to_particle",
                          "advect_velocity", "projection"})
        self.assertFalse([k for k in report["frames"][0]["diagnostics"]
                          if k.startswith("viscosity.")])
        proc, report = self.run_report(full, "--frames", "1")
        self.assertEqual(set(report["frames"][0]["stages"]),
                         {"advect_interfaces", "particle_to_grid", "grid_to_particle",
                          "interface_curvature", "advect_velocity", "viscosity", "projection"})
        self.assertIn("viscosity.iterations", report["frames"][0]["diagnostics"])

    def test_a_scripted_merge_is_reported_and_leaves_the_frames(self):
        """/events: two bubbles merge at frame 2; the event is on the progress output and in
        report.json, and the merged-away region has no grid from then on."""
        scene = tiny(name="merging", events=[{"frame": 2, "merge": ["bub2", "bub"]}],
                     output={"prefix": "tinyp", "grids": {"regions": True}})
        scene["regions"].append({"name": "bub2", "phase": "air",
                                 "shape": {"type": "circle", "center": [0.6, 0.5], "radius": 0.15}})
        proc, report = self.run_report(scene)
        self.assertIn("frame 2: bub2 merged into bub (/events/0)\n", proc.stdout)
        frames = report["frames"]
        self.assertEqual([len(f["events"]) for f in frames], [0, 1, 0])
        event = frames[1]["events"][0]
        self.assertEqual((event["kind"], event["regions"], event["reason"]),
                         ("merge", ["bub", "bub2"], "/events/0"))
        self.assertEqual([sorted(r["name"] for r in f["regions"]) for f in frames],
                         [["bub", "bub2", "pool"], ["bub", "pool"], ["bub", "pool"]])
        merged = next(r for r in frames[1]["regions"] if r["name"] == "bub")["volume"]
        self.assertAlmostEqual(merged / sum(event["volumes"]), 1.0, delta=0.01)
        self.assertIsNotNone(vdb, "/usr/bin/python3 needs pyopenvdb for this test")
        out = os.path.join(self.tmp, "out_merging")
        names = [{g.name for g in vdb.readAll(os.path.join(out, f"tinyp.000{n}.vdb"))[0]}
                 for n in (1, 2)]
        self.assertIn("bub2", names[0])
        self.assertNotIn("bub2", names[1])

    def test_emitted_bubbles_are_reported_and_written(self):
        """/emitters: the bubbles released are on the progress output once per frame, "emit"
        events in report.json, regions of their own in the report and grids in the frames."""
        emitter = {"name": "nozzle", "phase": "air", "box": {"min": [0.6, 0.2], "max": [0.8, 0.8]},
                   "rate": 24, "radius": 0.08, "start": 0.5 / 24}
        scene = tiny(name="emitting", emitters=[emitter],
                     output={"prefix": "tinyp", "grids": {"regions": True}})
        proc, report = self.run_report(scene)
        self.assertIn("frame 1: emitted nozzle.1 (1 bubble)\n", proc.stdout)
        self.assertIn(" emit_bubbles ", proc.stdout)  # the stages line
        frames = report["frames"]
        events = [e for f in frames for e in f["events"]]
        self.assertGreaterEqual(len(events), 1)
        for n, event in enumerate(events, start=1):
            self.assertEqual((event["kind"], event["regions"], event["reason"]),
                             ("emit", [f"nozzle.{n}", "pool"], "/emitters/0"))
            self.assertAlmostEqual(event["volumes"][0], event["volumes"][1], delta=1e-12)
        last = {r["name"]: r for r in frames[-1]["regions"]}
        for n in range(1, len(events) + 1):
            self.assertEqual(last[f"nozzle.{n}"]["phase"], "gas")
        self.assertIsNotNone(vdb, "/usr/bin/python3 needs pyopenvdb for this test")
        out = os.path.join(self.tmp, "out_emitting")
        grids = {g.name for g in vdb.readAll(os.path.join(out, "tinyp.0001.vdb"))[0]}
        self.assertIn("nozzle.1", grids)

    def test_prescribed_velocity_runs_only_the_tracker(self):
        scene = tiny(name="kinematic", velocity={"prescribed": {"x": "2 + 0*t", "y": "0"}},
                     surface_tension=0.07)
        proc = bubblesim("validate", self.write("kinematic.json", scene))
        self.assertEqual(proc.returncode, OK, proc.stderr)
        self.assertIn("prescribed_velocity", proc.stdout)
        for solve in ("advect_velocity", "projection", "interface_curvature"):
            self.assertNotIn(solve, proc.stdout)
        proc, report = self.run_report(scene)
        self.assertIn("stages: prescribed_velocity advect_interfaces particle_to_grid "
                      "grid_to_particle\n", proc.stdout)
        x0 = TINY["regions"][0]["shape"]["center"][0]
        for row in report["frames"]:
            self.assertEqual(set(row["stages"]), {"prescribed_velocity", "advect_interfaces",
                                                  "particle_to_grid", "grid_to_particle"})
            self.assertEqual(row["dt_limit"], "cfl")
            self.assertEqual(row["substeps"], 2)  # dt <= dx / 2 = 1/32 s < 1/24 s
            bub = next(r for r in row["regions"] if r["name"] == "bub")
            # Carried along at 2 m/s: within a tenth of a cell (dx = 1/16).
            self.assertAlmostEqual(bub["centroid"][0], x0 + 2 * row["time"], delta=0.1 / 16)
        with open(os.path.join(self.tmp, "out_kinematic", "scene.resolved.json")) as f:
            self.assertEqual(json.load(f)["velocity"]["prescribed"]["y"], "0")

    def test_particle_output_with_mlsls(self):
        """output.grids.particles writes the MLSLS particles as a point grid to a file of its own
        per written frame; the level-set frame stays readable by pyopenvdb's readAll."""
        scene = tiny(name="points", method={"tracker": "mlsls"},
                     output={"prefix": "tinyp", "grids": {"particles": True}})
        proc, report = self.run_report(scene, "--frames", "2-3")
        out = os.path.join(self.tmp, "out_points")
        self.assertEqual(sorted(n for n in os.listdir(out) if n.endswith(".vdb")),
                         ["tinyp.0002.vdb", "tinyp.0003.vdb", "tinyp_particles.0002.vdb",
                          "tinyp_particles.0003.vdb"])
        self.assertNotIn("particles_file", report["frames"][0])  # frame 1: not written
        for row in report["frames"][1:]:
            self.assertEqual(row["particles_file"],
                             os.path.join(out, "tinyp_particles.%04d.vdb" % row["frame"]))
            self.assertEqual(row["bytes"], os.path.getsize(row["file"]) +
                             os.path.getsize(row["particles_file"]))
            self.assertGreater(row["memory"]["particle_bytes"], 0)
        info = bubblesim("info", report["frames"][2]["particles_file"])
        self.assertEqual(info.returncode, OK, info.stderr)
        self.assertIn("- particles: class unknown, type ptdataidx32", info.stdout)
        self.assertIn("attributes N P region", info.stdout)
        self.assertIn("region_names = pool,bub", info.stdout)
        points = int(info.stdout.split("points ")[1].split(",")[0])
        self.assertGreater(points, 100)  # both regions sample a circle of 15 cells' perimeter
        if vdb is not None:
            grids, _ = vdb.readAll(report["frames"][2]["file"])
            self.assertEqual([g.name for g in grids], ["surface"])

    def test_region_id_output(self):
        """output.grids.region_ids writes chi_G as an Int32Grid to a file of its own per written
        frame (listed in report.json, counted in its bytes); the frame stays readable by
        pyopenvdb's readAll, and --force removes the side files with the run."""
        scene = tiny(name="ids", output={"prefix": "tinyr", "grids": {"region_ids": True}})
        _, report = self.run_report(scene, "--frames", "2")
        out = os.path.join(self.tmp, "out_ids")
        self.assertEqual(sorted(n for n in os.listdir(out) if n.endswith(".vdb")),
                         ["tinyr.0002.vdb", "tinyr_regions.0002.vdb"])
        row = report["frames"][1]
        self.assertEqual(row["region_ids_file"], os.path.join(out, "tinyr_regions.0002.vdb"))
        self.assertEqual(row["bytes"], os.path.getsize(row["file"]) +
                         os.path.getsize(row["region_ids_file"]))
        info = bubblesim("info", row["region_ids_file"])
        self.assertEqual(info.returncode, OK, info.stderr)
        self.assertIn("- region: class unknown, type int32", info.stdout)
        self.assertIn("region_names = pool,bub", info.stdout)
        if vdb is not None:
            grids, _ = vdb.readAll(row["file"])
            self.assertEqual([g.name for g in grids], ["surface"])
        path = self.write("other.json", tiny(name="other"))
        proc = bubblesim("run", path, "--out", out, "--frames", "1", "--force")
        self.assertEqual(proc.returncode, OK, proc.stderr)
        self.assertNotIn("tinyr_regions.0002.vdb", os.listdir(out))

    def test_initial_velocity_starts_the_flow(self):
        scene = tiny(name="spun", gravity=[0, 0],
                     velocity={"initial": {"x": "-4*sin(pi*x)^2*sin(2*pi*y)",
                                           "y": "4*sin(pi*y)^2*sin(2*pi*x)"}})
        _, report = self.run_report(scene, "--frames", "1")
        stages = set(report["frames"][0]["stages"])
        self.assertIn("projection", stages)
        self.assertIn("advect_velocity", stages)
        self.assertNotIn("prescribed_velocity", stages)
        # The flow moves from t = 0: max|u| = 4 binds the first substeps (dx / 4 < 1/24 s).
        self.assertEqual(report["frames"][0]["dt_limit"], "cfl")

    def test_set_changes_frame_count(self):
        scene = self.write("tiny.json", TINY)
        out = os.path.join(self.tmp, "out")
        proc = bubblesim("run", scene, "--set", "/time/frames=2", "--out", out)
        self.assertEqual(proc.returncode, OK, proc.stderr)
        self.assertEqual(sorted(n for n in os.listdir(out) if n.endswith(".vdb")),
                         ["tinyp.0001.vdb", "tinyp.0002.vdb"])
        with open(os.path.join(out, "report.json")) as f:
            report = json.load(f)
        self.assertEqual(len(report["frames"]), 2)
        with open(os.path.join(out, "scene.resolved.json")) as f:
            self.assertEqual(json.load(f)["time"]["frames"], 2)
        # And --frames may now ask for frame 2 but not 3.
        proc = bubblesim("run", scene, "--set", "/time/frames=2", "--frames", "3",
                         "--out", os.path.join(self.tmp, "out3"))
        self.assertEqual(proc.returncode, USAGE)
        proc = bubblesim("validate", scene, "--set", "/time/frames=7")
        self.assertEqual(proc.returncode, OK, proc.stderr)
        self.assertIn("7 frames", proc.stdout)

    def test_sigterm_stops_after_a_complete_frame(self):
        self.check_stop_signal(signal.SIGTERM)

    def test_sigint_and_sigusr1_stop_too(self):
        for sig in (signal.SIGINT, signal.SIGUSR1):
            with self.subTest(signal=sig.name):
                self.check_stop_signal(sig)

    def test_sigterm_right_after_start_is_graceful(self):
        # The first stdout line comes after the output folder and scene.resolved.json exist: a
        # SIGTERM from then on must stop the run cleanly (75 and a report.json that says it
        # stopped), not kill it by the default action with the folder half made.
        scene = self.write("long.json", tiny(**{"name": "long", "domain/resolution": 256,
                                                "time/frames": 2000, "output/prefix": "long"}))
        for trial in range(6):  # the window is a race: try a few times
            with self.subTest(trial=trial):
                out = os.path.join(self.tmp, "early%d" % trial)
                proc = subprocess.Popen([BINARY, "run", scene, "--out", out, "--backend", "cpu"],
                                        stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                        text=True)
                try:
                    first = proc.stdout.readline()
                    proc.send_signal(signal.SIGTERM)
                    _, stderr = proc.communicate(timeout=30)
                finally:
                    if proc.poll() is None:
                        proc.kill()
                        proc.wait()
                self.assertTrue(first.startswith("bubblesim"), first)
                self.assertEqual(proc.returncode, STOPPED,
                                 "SIGTERM after %r: exit %s, stderr:\n%s; folder holds %s"
                                 % (first.strip(), proc.returncode, stderr,
                                    sorted(os.listdir(out)) if os.path.isdir(out) else None))
                names = os.listdir(out)
                self.assertFalse([n for n in names if n.startswith(".")], names)
                with open(os.path.join(out, "report.json")) as f:
                    self.assertIn("stopped", json.load(f)["status"])

    def check_stop_signal(self, sig):
        """A run of many frames, signalled after its first frame line: exits 75 and leaves only
        complete frames, each readable, and a report that says it stopped."""
        self.assertIsNotNone(vdb, "/usr/bin/python3 needs pyopenvdb for this test")
        scene = self.write("long.json", tiny(**{"name": "long", "domain/resolution": 256,
                                                "time/frames": 2000, "output/prefix": "long"}))
        out = os.path.join(self.tmp, "out_" + sig.name)
        proc = subprocess.Popen([BINARY, "run", scene, "--out", out, "--backend", "cpu"],
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        try:
            first = None
            for line in proc.stdout:  # the binary flushes after every progress line
                if line.startswith("frame"):
                    first = line
                    break
            self.assertIsNotNone(first, "no 'frame' progress line on stdout")
            proc.send_signal(sig)
            stdout, stderr = proc.communicate(timeout=30)
        finally:
            if proc.poll() is None:
                proc.kill()
                proc.wait()
        self.assertEqual(proc.returncode, STOPPED, "stderr:\n" + stderr)
        self.assertIn("stopped", stderr)
        names = sorted(os.listdir(out))
        self.assertFalse([n for n in names if n.startswith(".")],
                         "hidden temp files left: %s" % names)
        vdbs = [n for n in names if n.endswith(".vdb")]
        self.assertEqual(set(names) - set(vdbs),
                         {"report.json", "scene.resolved.json", "checkpoints"})
        # The last complete frame is checkpointed before exiting 75.
        self.assertEqual(os.listdir(os.path.join(out, "checkpoints")),
                         ["ckpt.%04d.bin" % len(vdbs)])
        self.assertGreaterEqual(len(vdbs), 1)
        self.assertLess(len(vdbs), 2000, "the signal did not stop the run")
        self.assertEqual(vdbs, ["long.%04d.vdb" % f for f in range(1, len(vdbs) + 1)])
        for name in vdbs:
            grids, meta = vdb.readAll(os.path.join(out, name))
            self.assertEqual([g.name for g in grids], ["surface"], name)
            self.assertGreater(grids[0].activeVoxelCount(), 0, name)
            self.assertEqual(meta["frame"], int(name.split(".")[1]))
        with open(os.path.join(out, "report.json")) as f:
            report = json.load(f)
        self.assertIn("stopped", report["status"])
        self.assertIn(str(int(sig)), report["status"])
        self.assertEqual(len(report["frames"]), len(vdbs))
        for row, name in zip(report["frames"], vdbs):
            self.assertTrue(row["file"].endswith(name))


class Checkpoints(CliTestCase):
    """--checkpoint-every, --resume, --resume-from, --force (docs/batch.md "Checkpoint and
    resume"): a run stopped and resumed writes the same frames, byte for byte, as one that was
    not, on the same backend and thread count."""

    # The only report fields that may differ between runs: measurements of the process (memory
    # follows allocator history: vector capacities, pages touched), not of the simulation.
    TIMING = ("wall_s", "stages", "memory")

    def scene(self, tracker, frames=6):
        scene = tiny(**{"name": "ck", "time/frames": frames,
                        "output/prefix": "ck"})
        if tracker == "prescribed":  # kinematic, time-dependent: the stage plans its substeps
            scene["velocity"] = {"prescribed": {"x": "0.5 + 2*t", "y": "0.3*sin(6*t)"}}
        else:
            scene["method"]["tracker"] = tracker
        return self.write("ck_%s.json" % tracker, scene)

    def run_ok(self, *args, code=OK):
        proc = bubblesim("run", *args, "--threads", "2", "--backend", "cpu", timeout=120)
        self.assertEqual(proc.returncode, code, "stdout:\n%s\nstderr:\n%s"
                         % (proc.stdout, proc.stderr))
        return proc

    def rows(self, out):
        with open(os.path.join(out, "report.json")) as f:
            report = json.load(f)
        rows = []
        for row in report["frames"]:
            row = {k: v for k, v in row.items() if k not in self.TIMING}
            row["file"] = os.path.basename(row["file"]) if row["file"] else None
            rows.append(row)
        return report, rows

    def assert_same_frames(self, reference, resumed, frames):
        # Every OpenVDB file carries its own UUID: compare the grids, voxel by voxel, bit for bit
        # (float32 values compared exactly), and the file metadata.
        self.assertIsNotNone(vdb, "/usr/bin/python3 needs pyopenvdb for this test")

        def content(path):
            grids, meta = vdb.readAll(path)
            voxels = {}
            for g in grids:
                voxels[g.name] = sorted((tuple(v["min"]), tuple(v["max"]), v["value"], v["active"])
                                        for v in g.iterAllValues())
                voxels[g.name + ".background"] = g.background
            return voxels, dict(meta)

        for f in range(1, frames + 1):
            name = "ck.%04d.vdb" % f
            self.assertTrue(content(os.path.join(reference, name)) ==
                            content(os.path.join(resumed, name)),
                            "%s differs after resuming" % name)
        report_a, rows_a = self.rows(reference)
        report_b, rows_b = self.rows(resumed)
        self.assertEqual(report_b["status"], "complete")
        self.assertEqual([r["frame"] for r in rows_b], list(range(1, frames + 1)))
        self.assertEqual(rows_a, rows_b)

    def test_resume_is_bit_identical(self):
        for tracker in ("levelset", "mlsls", "prescribed"):
            with self.subTest(tracker=tracker):
                scene = self.scene(tracker)
                full = os.path.join(self.tmp, "full_" + tracker)
                self.run_ok(scene, "--out", full)
                # Stopped after frame 5 (--frames), checkpoints after frames 2 and 4.
                part = os.path.join(self.tmp, "part_" + tracker)
                self.run_ok(scene, "--out", part, "--checkpoint-every", "2", "--frames", "1-5")
                self.assertEqual(sorted(os.listdir(os.path.join(part, "checkpoints"))),
                                 ["ckpt.0002.bin", "ckpt.0004.bin"])
                proc = self.run_ok(scene, "--out", part, "--resume")
                self.assertIn("resuming after frame 4", proc.stdout)
                self.assertEqual(proc.stdout.count("\nframe "), 2, proc.stdout)  # 5 and 6
                self.assert_same_frames(full, part, 6)
                if tracker == "levelset":  # --resume-from picks an older one
                    proc = self.run_ok(scene, "--out", part, "--resume-from", "2")
                    self.assertIn("resuming after frame 2", proc.stdout)
                    self.assert_same_frames(full, part, 6)

    def test_sigterm_checkpoints_and_resume_is_bit_identical(self):
        # Signalled during frame 2 (frames of 128² take a while): the state at the end of frame
        # 1 is checkpointed, the partial frame 2 is dropped and simulated again on resume.
        scene = self.write("sig.json", tiny(**{
            "name": "ck", "domain/resolution": 96, "time/frames": 3, "output/prefix": "ck"}))
        full = os.path.join(self.tmp, "full")
        self.run_ok(scene, "--out", full)
        out = os.path.join(self.tmp, "sig")
        proc = subprocess.Popen(
            [BINARY, "run", scene, "--out", out, "--threads", "2", "--backend", "cpu",
             "--checkpoint-every", "5"],
            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        try:
            line = proc.stdout.readline()
            while line and not line.startswith("frame"):
                line = proc.stdout.readline()
            proc.send_signal(signal.SIGTERM)
            _, stderr = proc.communicate(timeout=60)
        finally:
            if proc.poll() is None:
                proc.kill()
                proc.wait()
        self.assertEqual(proc.returncode, STOPPED, stderr)
        names = os.listdir(os.path.join(out, "checkpoints"))
        self.assertEqual(len(names), 1, names)
        self.assertTrue(names[0].startswith("ckpt.000"), names)
        resumed = self.run_ok(scene, "--out", out, "--resume")
        self.assertIn("resuming after frame " + str(int(names[0][5:9])), resumed.stdout)
        self.assert_same_frames(full, out, 3)

    def test_damaged_checkpoints_are_skipped(self):
        scene = self.scene("levelset")
        out = os.path.join(self.tmp, "damaged")
        self.run_ok(scene, "--out", out, "--checkpoint-every", "1", "--frames", "1-4",
                    "--keep-checkpoints", "3")
        folder = os.path.join(out, "checkpoints")
        self.assertEqual(sorted(os.listdir(folder)),
                         ["ckpt.0002.bin", "ckpt.0003.bin", "ckpt.0004.bin"])
        newest = os.path.join(folder, "ckpt.0004.bin")
        with open(newest, "r+b") as f:  # one payload byte flipped
            f.seek(-10, os.SEEK_END)
            byte = f.read(1)
            f.seek(-10, os.SEEK_END)
            f.write(bytes([byte[0] ^ 0xFF]))
        with open(os.path.join(folder, "ckpt.0003.bin"), "r+b") as f:
            f.truncate(100)
        proc = self.run_ok(scene, "--out", out, "--resume")
        self.assertIn("ckpt.0004.bin", proc.stderr)
        self.assertIn("checksum", proc.stderr)
        self.assertIn("ckpt.0003.bin", proc.stderr)
        self.assertIn("truncated", proc.stderr)
        self.assertIn("resuming after frame 2", proc.stdout)
        full = os.path.join(self.tmp, "full")
        self.run_ok(scene, "--out", full)
        self.assert_same_frames(full, out, 6)
        with open(newest, "wb") as f:
            f.write(b"nonsense")
        proc = self.run_ok(scene, "--out", out, "--resume-from", "4", code=NO_INPUT)
        self.assertIn("bad magic", proc.stderr)

    def test_changed_scene_is_refused_without_force(self):
        scene = self.scene("levelset")
        out = os.path.join(self.tmp, "changed")
        self.run_ok(scene, "--out", out, "--checkpoint-every", "2", "--frames", "1-3")
        proc = self.run_ok(scene, "--out", out, "--resume", "--set", "/phases/air/density=1.5",
                           code=BAD_SCENE)
        self.assertIn("ckpt.0002.bin", self.error_line(proc))
        self.assertIn("--force", self.error_line(proc))
        proc = self.run_ok(scene, "--out", out, "--resume", "--force",
                           "--set", "/phases/air/density=1.5")
        self.assertIn("--force", proc.stderr)
        self.assertIn("resuming after frame 2", proc.stdout)


class Batch(CliTestCase):
    """Sweeps (--vary), Slurm variables, output size and --max-memory (docs/batch.md)."""

    def sweep(self, *args, out=None, env=None):
        scene = self.write("tiny.json", TINY)
        extra = ["--out", out] if out else []
        return bubblesim("sweep", scene, *args, *extra, env=env)

    def rows(self, proc):
        """The table rows of `bubblesim sweep`: lists of cells, header first."""
        lines = proc.stdout.splitlines()
        start = next(i for i, l in enumerate(lines) if l.startswith("index"))
        return [l.split() for l in lines[start:] if l and not l.startswith("wrote")]

    def read_json(self, *parts):
        with open(os.path.join(*parts)) as f:
            return json.load(f)

    def test_sweep_is_the_product_with_the_last_vary_fastest(self):
        out = os.path.join(self.tmp, "sweep")
        proc = self.sweep("--vary", "/time/frames=1,2", "--vary", "/surface_tension=0,0.01,0.02",
                          out=out)
        self.assertEqual(proc.returncode, OK, proc.stderr)
        self.assertIn("6 variant(s)", proc.stdout)
        rows = self.rows(proc)
        self.assertEqual(rows[0][:5], ["index", "/time/frames", "/surface_tension", "seed", "hash"])
        self.assertEqual([r[:3] for r in rows[1:]],
                         [["0", "1", "0"], ["1", "1", "0.01"], ["2", "1", "0.02"],
                          ["3", "2", "0"], ["4", "2", "0.01"], ["5", "2", "0.02"]])
        self.assertEqual(sorted(os.listdir(out)),
                         ["manifest.json"] + ["variant_%d.json" % i for i in range(6)])
        manifest = self.read_json(out, "manifest.json")
        self.assertEqual(manifest["count"], 6)
        self.assertTrue(manifest["base"]["path"].endswith("tiny.json"))
        self.assertEqual([v["values"] for v in manifest["variants"]][4],
                         {"/time/frames": 2, "/surface_tension": 0.01})
        for i, v in enumerate(manifest["variants"]):
            self.assertEqual(v["index"], i)
            self.assertEqual(rows[i + 1][3:5], [str(v["seed"]), v["hash"]])
            scene = self.read_json(out, v["file"])
            self.assertEqual(scene["time"]["frames"], v["values"]["/time/frames"])
            self.assertEqual(scene["seed"], v["seed"])
            # Each variant file is a valid scene with the hash the manifest gives.
            check = bubblesim("validate", os.path.join(out, v["file"]))
            self.assertEqual(check.returncode, OK, check.stderr)
            self.assertIn("(hash %s)" % v["hash"], check.stdout)
        self.assertEqual(len({v["hash"] for v in manifest["variants"]}), 6)

    def test_sweep_array_values_and_commas(self):
        proc = self.sweep("--vary", "/domain/resolution=[16,16],[32,32]", "--vary",
                          '/output/prefix="a",b')
        self.assertEqual(proc.returncode, OK, proc.stderr)
        self.assertEqual([r[:3] for r in self.rows(proc)[1:]],
                         [["0", "[16,16]", '"a"'], ["1", "[16,16]", "b"],
                          ["2", "[32,32]", '"a"'], ["3", "[32,32]", "b"]])
        self.assertEqual(os.listdir(self.tmp), ["tiny.json"], "sweep without --out wrote files")

    def test_bad_variant_names_the_variant_and_the_pointer(self):
        out = os.path.join(self.tmp, "sweep")
        proc = self.sweep("--vary", "/surface_tension=0,0.01", "--vary", "/time/frames=2,0",
                          out=out)
        self.assertEqual(proc.returncode, BAD_SCENE, proc.stderr)
        self.assert_where(proc, "variant 1 (/surface_tension=0 /time/frames=0)", "/time/frames",
                          ">= 1")
        self.assertFalse(os.path.lexists(out), "a failing sweep created --out")
        self.assertNotIn("index", proc.stdout)
        # A variant whose region misses the domain fails as validate would.
        proc = self.sweep("--vary", "/regions/0/shape/center=[0.3,0.5],[5,5]")
        self.assertEqual(proc.returncode, BAD_SCENE, proc.stderr)
        self.assert_where(proc, "variant 1 (/regions/0/shape/center=[5,5])", "/regions/0/shape",
                          "outside the domain")
        # The same through run --task-index.
        scene = os.path.join(self.tmp, "tiny.json")
        self.assert_run_fails([scene, "--vary", "/time/frames=2,0", "--task-index", "1"],
                              BAD_SCENE, "variant 1 (/time/frames=0)", "/time/frames")
        for args, where in [(["--vary", "time/frames=1"], "--vary time/frames=1"),
                            (["--vary", "/time/frames=1,,2"], "--vary /time/frames=1,,2"),
                            (["--vary", "/time/frames=[1,2"], "--vary /time/frames=[1,2"),
                            (["--vary", "/a=1", "--vary", "/a=2"], "--vary /a")]:
            with self.subTest(args=args):
                proc = self.sweep(*args)
                self.assertEqual(proc.returncode, BAD_SCENE, proc.stderr)
                self.assert_where(proc, where)
        proc = bubblesim("sweep", scene)
        self.assertGreaterEqual(proc.returncode, 100, "sweep without --vary")

    def test_task_index_out_of_range_or_missing(self):
        scene = self.write("tiny.json", TINY)
        vary = ["--vary", "/time/frames=1,2"]
        self.assert_run_fails([scene, *vary, "--task-index", "2"], USAGE, "--task-index 2",
                              "out of range", "0-1")
        self.assert_run_fails([scene, *vary, "--task-index", "-1"], USAGE, "--task-index -1",
                              "0-1")
        self.assert_run_fails([scene, *vary, "--task-index", "one"], USAGE, "--task-index one")
        self.assert_run_fails([scene, *vary], USAGE, "--vary", "--task-index",
                              "SLURM_ARRAY_TASK_ID")
        self.assert_run_fails([scene, *vary], USAGE, "SLURM_ARRAY_TASK_ID=5", "out of range",
                              env={"SLURM_ARRAY_TASK_ID": "5"})
        self.assert_run_fails([scene, *vary], USAGE, "SLURM_ARRAY_TASK_ID=x",
                              env={"SLURM_ARRAY_TASK_ID": "x"})
        self.assert_run_fails([scene, "--task-index", "0"], USAGE, "--task-index 0", "--vary")

    def test_slurm_array_task_id_picks_the_variant(self):
        scene = self.write("tiny.json", TINY)
        out = os.path.join(self.tmp, "runs")
        vary = ["--vary", "/time/frames=1,2", "--vary", "/output/prefix=p,q"]
        proc = bubblesim("run", scene, *vary, "--out", out, env={"SLURM_ARRAY_TASK_ID": "2"})
        self.assertEqual(proc.returncode, OK, proc.stderr)
        self.assertIn("variant 2 of 4: /time/frames=2 /output/prefix=p", proc.stdout)
        self.assertEqual(os.listdir(out), ["variant_2"])
        folder = os.path.join(out, "variant_2")
        self.assertEqual(sorted(n for n in os.listdir(folder) if n.endswith(".vdb")),
                         ["p.0001.vdb", "p.0002.vdb"])
        report = self.read_json(folder, "report.json")
        self.assertEqual(report["scene"]["variant"]["index"], 2)
        self.assertEqual(report["scene"]["variant"]["count"], 4)
        self.assertEqual(report["scene"]["variant"]["values"],
                         {"/time/frames": 2, "/output/prefix": "p"})
        # --task-index wins over the variable.
        proc = bubblesim("run", scene, *vary, "--out", out, "--task-index", "1",
                         env={"SLURM_ARRAY_TASK_ID": "2"})
        self.assertEqual(proc.returncode, OK, proc.stderr)
        self.assertEqual(sorted(os.listdir(out)), ["variant_1", "variant_2"])
        # Without --vary the variable is ignored.
        proc = bubblesim("run", scene, "--out", os.path.join(self.tmp, "plain"),
                         env={"SLURM_ARRAY_TASK_ID": "2"})
        self.assertEqual(proc.returncode, OK, proc.stderr)
        self.assertTrue(os.path.exists(os.path.join(self.tmp, "plain", "report.json")))

    def test_variant_seeds_differ_and_are_reproducible(self):
        scene = self.write("tiny.json", tiny(seed=11))
        vary = ["--vary", "/surface_tension=0,0.01,0.02"]
        sweep_out = os.path.join(self.tmp, "sweep")
        proc = bubblesim("sweep", scene, *vary, "--out", sweep_out)
        self.assertEqual(proc.returncode, OK, proc.stderr)
        manifest = self.read_json(sweep_out, "manifest.json")
        self.assertEqual(manifest["base"]["seed"], 11)
        seeds = [v["seed"] for v in manifest["variants"]]
        self.assertEqual(len(set(seeds)), 3, seeds)
        runs = {}
        for name, index in (("a", 1), ("b", 1), ("c", 2)):
            out = os.path.join(self.tmp, name)
            proc = bubblesim("run", scene, *vary, "--task-index", str(index), "--out", out,
                             "--frames", "2")
            self.assertEqual(proc.returncode, OK, proc.stderr)
            folder = os.path.join(out, "variant_%d" % index)
            runs[name] = (self.read_json(folder, "scene.resolved.json"),
                          self.read_json(folder, "report.json"))
        resolved, report = runs["a"]
        self.assertEqual(resolved["seed"], seeds[1])
        self.assertEqual(report["scene"]["variant"]["seed"], seeds[1])
        self.assertEqual(report["scene"]["hash"], manifest["variants"][1]["hash"])
        self.assertIn("(seed %d)" % seeds[1], bubblesim(
            "run", scene, *vary, "--task-index", "1", "--out", os.path.join(self.tmp, "d"),
            "--frames", "1").stdout)
        # The same variant again: the same resolved scene and the same results.
        self.assertEqual(runs["b"][0], resolved)
        volumes = lambda r: [[g["volume"] for g in f["regions"]] for f in r["frames"]]
        self.assertEqual(volumes(runs["b"][1]), volumes(report))
        self.assertEqual(runs["c"][0]["seed"], seeds[2])
        # Reproducible on its own: the variant file runs to the same hash.
        proc = bubblesim("run", os.path.join(sweep_out, "variant_1.json"), "--frames", "1",
                         "--out", os.path.join(self.tmp, "alone"))
        self.assertEqual(proc.returncode, OK, proc.stderr)
        alone = self.read_json(self.tmp, "alone", "report.json")
        self.assertEqual(alone["scene"]["hash"], report["scene"]["hash"])

    def test_slurm_cpus_per_task_sets_the_thread_count(self):
        scene = self.write("tiny.json", TINY)
        for env, args, threads, source in [({"SLURM_CPUS_PER_TASK": "1"}, [], 1,
                                             "SLURM_CPUS_PER_TASK"),
                                            ({"SLURM_CPUS_PER_TASK": "1"}, ["--threads", "2"], 2,
                                             "--threads")]:
            with self.subTest(args=args):
                out = os.path.join(self.tmp, "t%d" % threads)
                proc = bubblesim("run", scene, "--out", out, "--frames", "1", *args, env=env)
                self.assertEqual(proc.returncode, OK, proc.stderr)
                report = self.read_json(out, "report.json")
                self.assertEqual(report["machine"]["threads"], threads)
                self.assertEqual(report["machine"]["threads_source"], source)
                expected = "%d threads" % threads
                if source == "SLURM_CPUS_PER_TASK":
                    expected += " (SLURM_CPUS_PER_TASK)"
                self.assertIn(expected, proc.stdout.splitlines()[0])
        for bad in ("abc", "0", "-2", "2x"):
            with self.subTest(value=bad):
                self.assert_run_fails([scene], USAGE, "SLURM_CPUS_PER_TASK=" + bad,
                                      "--threads", env={"SLURM_CPUS_PER_TASK": bad})

    def test_output_size_estimated_and_reported(self):
        scene = self.write("tiny.json", tiny(**{"output/grids": {"regions": True}}))
        proc = bubblesim("validate", scene)
        self.assertEqual(proc.returncode, OK, proc.stderr)
        line = next(l for l in proc.stdout.splitlines() if l.startswith("output size:"))
        estimate = int(line.split("about ")[1].split(" bytes")[0])
        self.assertGreater(estimate, 0)
        out = os.path.join(self.tmp, "out")
        proc = bubblesim("run", scene, "--out", out, "--frames", "2-3")
        self.assertEqual(proc.returncode, OK, proc.stderr)
        report = self.read_json(out, "report.json")
        self.assertIsNone(report["frames"][0]["bytes"])
        sizes = []
        for row in report["frames"][1:]:
            self.assertEqual(row["bytes"], os.path.getsize(row["file"]))
            sizes.append(row["bytes"])
        output = report["output"]
        self.assertEqual(output["estimated_bytes_per_frame"], estimate)
        self.assertEqual(output["files"], 2)
        self.assertEqual(output["bytes_written"], sum(sizes))
        self.assertEqual(output["bytes_per_frame"], round(sum(sizes) / 2))
        # An estimate, not a measurement: the right order of magnitude, usually above.
        self.assertLess(sizes[0], 2 * estimate)
        self.assertGreater(sizes[0], estimate / 10)

    def test_max_memory_caps_the_estimate(self):
        scene = self.write("tiny.json", TINY)
        proc = bubblesim("validate", scene, "--max-memory", "1K")
        self.assertEqual(proc.returncode, BAD_SCENE, proc.stderr)
        self.assert_where(proc, "/domain/resolution", "--max-memory", "1.00 KiB", "needs about")
        self.assert_run_fails([scene, "--max-memory", "1K"], BAD_SCENE, "/domain/resolution",
                              "--max-memory")
        proc = bubblesim("validate", scene, "--max-memory", "8G")
        self.assertEqual(proc.returncode, OK, proc.stderr)
        self.assertIn("--max-memory 8.00 GiB", proc.stdout)
        proc = self.sweep("--vary", "/domain/resolution=16,2048", "--max-memory", "64M")
        self.assertEqual(proc.returncode, BAD_SCENE, proc.stderr)
        self.assert_where(proc, "variant 1 (/domain/resolution=2048)", "/domain/resolution",
                          "--max-memory")
        for bad in ("lots", "8X", "-1G", "0"):
            with self.subTest(value=bad):
                proc = bubblesim("validate", scene, "--max-memory", bad)
                self.assertEqual(proc.returncode, USAGE, proc.stderr)
                self.assert_where(proc, "--max-memory " + bad)
                self.assert_run_fails([scene, "--max-memory", bad], USAGE, "--max-memory " + bad)


def main():
    global BINARY
    if len(sys.argv) < 2:
        print("usage: %s <path/to/bubblesim> [unittest args]" % sys.argv[0], file=sys.stderr)
        return 2
    BINARY = os.path.abspath(sys.argv.pop(1))
    for name in SLURM_VARIABLES:
        os.environ.pop(name, None)
    if not os.access(BINARY, os.X_OK):
        print("not an executable: %s" % BINARY, file=sys.stderr)
        return 2
    result = unittest.main(exit=False, verbosity=2).result
    return 0 if result.wasSuccessful() else 1


if __name__ == "__main__":
    sys.exit(main())
