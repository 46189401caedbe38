#!/usr/bin/python3
"""Keeps configs/schema/scene.schema.json and the scene parser from drifting apart.

Usage: /usr/bin/python3 tests/schema/test_schema.py <configs-dir> <path-to-bubblesim>

  (a) every *.json under <configs-dir> (recursively, except schema/) validates against the schema
      and its "$schema" (when present) points at that schema file;
  (b) every one of them is accepted by `bubblesim validate` (exit 0);
  (c) deliberately bad documents are rejected by BOTH the schema and `bubblesim validate`
      (exit 65, the error naming the right JSON pointer), and edge-case good documents are
      accepted by both.

Exits 0 when everything passes, 1 otherwise.
"""

import copy
import json
import os
import pathlib
import subprocess
import sys
import tempfile
import unittest

import jsonschema

EXIT_OK = 0
EXIT_BAD_SCENE = 65

CONFIGS: pathlib.Path = pathlib.Path()
BUBBLESIM: str = ""
SCHEMA_PATH: pathlib.Path = pathlib.Path()
VALIDATOR = None


def schema_errors(document):
    """Schema error messages for `document` (empty when it is valid), each with its JSON path."""
    errors = sorted(VALIDATOR.iter_errors(document), key=lambda e: list(e.absolute_path))
    return ["/" + "/".join(str(p) for p in e.absolute_path) + ": " + e.message for e in errors]


def run_validate(path):
    """Runs `bubblesim validate path`; returns (exit code, stderr)."""
    proc = subprocess.run([BUBBLESIM, "validate", str(path)], stdout=subprocess.PIPE,
                          stderr=subprocess.PIPE, text=True, timeout=60)
    return proc.returncode, proc.stderr.strip()


def scene_files():
    files = []
    for p in sorted(CONFIGS.rglob("*.json")):
        rel = p.relative_to(CONFIGS)
        if rel.parts[0] == "schema":
            continue
        files.append(p)
    return files


# --- Small valid scenes that the bad and edge-case documents are derived from -----------------

def base_2d():
    return {
        "dimension": 2,
        "domain": {"size": [1, 1], "resolution": 16},
        "phases": {"water": {"kind": "liquid", "density": 1000},
                   "air": {"kind": "gas", "density": 1.2}},
        "ambient": {"name": "water", "phase": "water"},
        "regions": [{"name": "bubble", "phase": "air",
                     "shape": {"type": "circle", "center": [0.5, 0.5], "radius": 0.2}}],
    }


# An emitter that base_2d accepts: air bubbles (at least one cell, 1/16) in its water ambient.
EMITTER = {"name": "nozzle", "phase": "air", "box": {"min": [0.2, 0.1], "max": [0.8, 0.3]},
           "rate": 10, "radius": 0.08}


def base_3d():
    return {
        "dimension": 3,
        "domain": {"origin": [0, 0, 0], "size": [1, 2, 1], "resolution": 8},
        "time": {"fps": 24, "frames": 2},
        "phases": {"water": {"kind": "liquid", "density": 1000},
                   "air": {"kind": "gas", "density": 1.2}},
        "ambient": {"name": "air", "phase": "air"},
        "regions": [
            {"name": "bath", "phase": "water",
             "shape": {"type": "difference", "shapes": [
                 {"type": "halfspace", "point": [0, 1, 0], "normal": [0, 1, 0]},
                 {"type": "sphere", "center": [0.5, 0.5, 0.5], "radius": 0.25}]}},
            {"name": "bubble", "phase": "air",
             "shape": {"type": "sphere", "center": [0.5, 0.5, 0.5], "radius": 0.25}},
        ],
        "boundary": {"y+": "open", "z-": "wall_free_slip", "z+": "wall_free_slip"},
    }


# A jet that base_3d accepts: water poured into its bath through the open top (dx = 1/8).
SOURCE = {"name": "jet", "region": "bath", "side": "y+", "centre": [0.5, 0.5], "radius": 0.25,
          "speed": 1}


def edit(base, *changes):
    """A copy of base() with changes applied: (pointer, value) sets, (pointer,) deletes."""
    doc = copy.deepcopy(base())
    for change in changes:
        tokens = [t.replace("~1", "/").replace("~0", "~") for t in change[0].split("/")[1:]]
        parent = doc
        for t in tokens[:-1]:
            parent = parent[int(t)] if isinstance(parent, list) else parent.setdefault(t, {})
        last = int(tokens[-1]) if isinstance(parent, list) else tokens[-1]
        if len(change) == 1:
            del parent[last]
        else:
            parent[last] = change[1]
    return doc


# (name, document, text the parser's error must contain)
BAD_DOCUMENTS = [
    ("unknown_key", edit(base_2d, ("/gravty", [0, -9.81])), "/gravty: unknown key"),
    ("unknown_key_nested", edit(base_2d, ("/regions/0/shape/radus", 0.1)),
     "/regions/0/shape/radus: unknown key"),
    ("unknown_key_other_shape_type", edit(base_2d, ("/regions/0/shape/min", [0, 0])),
     "/regions/0/shape/min: unknown key"),
    ("wrong_type", edit(base_2d, ("/time", {"fps": "fast"})), "/time/fps: must be a number"),
    ("wrong_type_bool", edit(base_2d, ("/output", {"grids": {"surface": 1}})),
     "/output/grids/surface: must be true or false"),
    ("missing_required_key", edit(base_2d, ("/domain",)), 'missing required key "domain"'),
    ("missing_density", edit(base_2d, ("/phases/air/density",)), 'missing required key "density"'),
    ("missing_shape_type", edit(base_2d, ("/regions/0/shape/type",)),
     '/regions/0/shape: missing required key "type"'),
    ("z_boundary_in_2d", edit(base_2d, ("/boundary", {"z-": "open"})), "/boundary/z-: unknown key"),
    ("cfl_3", edit(base_2d, ("/time", {"cfl": 3})), "/time/cfl: must be within [0.01, 2]"),
    ("cfl_0", edit(base_2d, ("/time", {"cfl": 0})), "/time/cfl: must be within [0.01, 2]"),
    ("narrow_band_2", edit(base_2d, ("/method", {"narrow_band": 2})), "/method/narrow_band"),
    ("pressure_tolerance_1", edit(base_2d, ("/method", {"pressure": {"tolerance": 1}})),
     "/method/pressure/tolerance"),
    ("dimension_4", edit(base_2d, ("/dimension", 4)), "/dimension: must be 2 or 3"),
    ("particles_per_cell_beyond_int", edit(base_2d, ("/method", {"mlsls": {"particles_per_cell":
                                                                       3000000000}})),
     "/method/mlsls/particles_per_cell: is out of the integer range"),
    ("resolution_beyond_1e9", edit(base_2d, ("/domain/resolution", [1500000000, 1500000000])),
     "/domain/resolution/0: is out of range"),
    ("resolution_0", edit(base_2d, ("/domain/resolution", 0)), "/domain/resolution: must be >= 1"),
    ("vector_length_2d", edit(base_2d, ("/gravity", [0, -9.81, 0])),
     "/gravity: must be an array of 2 numbers"),
    ("vector_length_2d_shape", edit(base_2d, ("/regions/0/shape", {
        "type": "union", "shapes": [{"type": "circle", "center": [0.5, 0.5, 0.5], "radius": 0.2}]})),
     "/regions/0/shape/shapes/0/center: must be an array of 2 numbers"),
    ("vector_length_3d_shape", edit(base_3d, ("/regions/1/shape/center", [0.5, 0.5])),
     "/regions/1/shape/center: must be an array of 3 numbers"),
    ("circle_in_3d", edit(base_3d, ("/regions/1/shape/type", "circle")),
     "/regions/1/shape/type: \"circle\" is a 2D shape"),
    ("ellipse_in_3d", edit(base_3d, ("/regions/1/shape", {
        "type": "ellipse", "center": [0.5, 0.5, 0.5], "semi_axes": [0.1, 0.2, 0.1]})),
     "/regions/1/shape/type: \"ellipse\" is a 2D shape"),
    ("semi_axis_0", edit(base_2d, ("/regions/0/shape", {
        "type": "ellipse", "center": [0.5, 0.5], "semi_axes": [0.1, 0]})),
     "/regions/0/shape/semi_axes/1: must be > 0"),
    ("rotation_axis_in_2d", edit(base_2d, ("/regions/0/shape", {
        "type": "ellipse", "center": [0.5, 0.5], "semi_axes": [0.1, 0.2],
        "rotation": {"degrees": 10, "axis": [0, 0, 1]}})),
     "/regions/0/shape/rotation/axis: unknown key"),
    ("mode_amplitude_0_6", edit(base_2d, ("/regions/0/shape/mode", {"n": 2, "amplitude": 0.6})),
     "/regions/0/shape/mode/amplitude: must be within [-0.5, 0.5]"),
    ("mode_n_1", edit(base_3d, ("/regions/1/shape/mode", {"n": 1, "amplitude": 0.1})),
     "/regions/1/shape/mode/n: must be >= 2"),
    ("mode_on_a_box", edit(base_2d, ("/regions/0/shape", {
        "type": "box", "min": [0.2, 0.2], "max": [0.4, 0.6], "mode": {"n": 2, "amplitude": 0.1}})),
     "/regions/0/shape/mode: unknown key"),
    ("zero_normal", edit(base_3d, ("/regions/0/shape/shapes/0/normal", [0, 0, 0])),
     "/regions/0/shape/shapes/0/normal: must not be the zero vector"),
    ("difference_of_one", edit(base_3d, ("/regions/0/shape/shapes", [{"type": "sphere",
                                                                      "center": [0.5, 1.5, 0.5],
                                                                      "radius": 0.1}])),
     "/regions/0/shape/shapes: a difference needs at least 2 shapes"),
    ("unknown_shape_type", edit(base_2d, ("/regions/0/shape/type", "torus")),
     "/regions/0/shape/type: unknown value"),
    ("unknown_boundary_kind", edit(base_3d, ("/boundary/x-", "wall")), "/boundary/x-: unknown value"),
    ("unknown_phase_kind", edit(base_2d, ("/phases/air/kind", "plasma")),
     "/phases/air/kind: unknown value"),
    ("density_0", edit(base_2d, ("/phases/air/density", 0)), "/phases/air/density: must be within [1e-06, 1e+08]"),
    ("non_portable_name", edit(base_2d, ("/regions/0/name", "my bubble")), "/regions/0/name"),
    ("no_phases", edit(base_2d, ("/phases", {})), "/phases: define at least one phase"),
    ("particles_with_levelset", edit(base_2d, ("/output", {"grids": {"particles": True}}),
                                     ("/method", {"tracker": "levelset"})),
     "/output/grids/particles: the levelset tracker has no particles"),
    ("interfacial_flow_thickness_0", edit(base_2d, ("/interfacial_flow", {"thickness": 0})),
     "/interfacial_flow/thickness: must be within (0, 1]"),
    ("interfacial_flow_spacing_too_fine", edit(base_2d, ("/interfacial_flow", {"spacing": 0.05})),
     "/interfacial_flow/spacing: must be >= 0.1"),
    ("interfacial_flow_unknown_key", edit(base_2d, ("/interfacial_flow", {"rupture": 1e-8})),
     '/interfacial_flow/rupture: unknown key "rupture"'),
    ("emitter_rate_0", edit(base_2d, ("/emitters", [dict(EMITTER, rate=0)])),
     "/emitters/0/rate: must be within (0, 1e+06]"),
    ("emitter_without_box", edit(base_2d, ("/emitters", [{k: v for k, v in EMITTER.items()
                                                           if k != "box"}])),
     '/emitters/0: missing required key "box"'),
    ("emitter_radius_negative", edit(base_2d, ("/emitters", [dict(EMITTER, radius=[-0.1, 0.1])])),
     "/emitters/0/radius/0: must be > 0"),
    ("emitter_start_negative", edit(base_2d, ("/emitters", [dict(EMITTER, start=-1)])),
     "/emitters/0/start: must be within [0, 1e+09]"),
    ("emitter_unknown_key", edit(base_2d, ("/emitters", [dict(EMITTER, size=1)])),
     '/emitters/0/size: unknown key "size"'),
    ("intersection_of_one", edit(base_2d, ("/regions/0/shape", {
        "type": "intersection", "shapes": [{"type": "circle", "center": [0.5, 0.5],
                                            "radius": 0.2}]})),
     "/regions/0/shape/shapes: an intersection needs at least 2 shapes"),
    ("source_speed_0", edit(base_3d, ("/sources", [dict(SOURCE, speed=0)])),
     "/sources/0/speed: must be within (0, 1e+06]"),
    ("source_without_side", edit(base_3d, ("/sources", [{k: v for k, v in SOURCE.items()
                                                          if k != "side"}])),
     '/sources/0: missing required key "side"'),
    ("source_side_misspelt", edit(base_3d, ("/sources", [dict(SOURCE, side="top")])),
     "/sources/0/side"),
    ("source_unknown_key", edit(base_3d, ("/sources", [dict(SOURCE, velocity=1)])),
     '/sources/0/velocity: unknown key "velocity"'),
    ("event_without_frame", edit(base_2d, ("/events", [{"merge": ["bubble", "water"]}])),
     '/events/0: missing required key "frame"'),
    ("event_frame_0", edit(base_2d, ("/events", [{"frame": 0, "merge": ["a", "b"]}])),
     "/events/0/frame: must be"),
    ("event_of_one_region", edit(base_2d, ("/events", [{"frame": 1, "merge": ["a"]}])),
     "/events/0/merge: must be two region names"),
    ("schema_key_nested", edit(base_2d, ("/time", {"$schema": "x"})), "/time/$schema: unknown key"),
    ("comment_number", edit(base_2d, ("/$comment", 7)), "/$comment: must be a string or an array"),
    ("comment_line_number", edit(base_2d, ("/$comment", ["a", 2])), "/$comment/1: must be a string"),
    ("velocity_both", edit(base_2d, ("/velocity", {"prescribed": {"x": "1"}, "initial": {"x": "1"}})),
     "/velocity/initial: give either"),
    ("velocity_z_in_2d", edit(base_2d, ("/velocity", {"prescribed": {"z": "1"}})),
     "/velocity/prescribed/z: a 2D scene has no z velocity"),
    ("velocity_number", edit(base_2d, ("/velocity", {"initial": {"x": 1}})),
     "/velocity/initial/x: must be a string"),
    ("velocity_empty_expression", edit(base_2d, ("/velocity", {"prescribed": {"y": ""}})),
     "/velocity/prescribed/y"),
    ("velocity_unknown_component", edit(base_3d, ("/velocity", {"prescribed": {"w": "1"}})),
     "/velocity/prescribed/w: unknown key"),
    ("velocity_unknown_key", edit(base_2d, ("/velocity", {"prescibed": {"x": "1"}})),
     "/velocity/prescibed: unknown key"),
]

# (name, document): edge cases both must accept, so the schema is never stricter than the parser.
GOOD_DOCUMENTS = [
    ("minimal_2d", base_2d()),
    ("minimal_3d", base_3d()),
    ("cfl_2", edit(base_2d, ("/time", {"cfl": 2}))),
    ("narrow_band_3_and_tolerance", edit(base_2d, ("/method", {"narrow_band": 3,
                                                              "pressure": {"tolerance": 0.5,
                                                                           "max_iterations": 1}}))),
    ("narrow_band_8", edit(base_2d, ("/method", {"narrow_band": 8, "tracker": "levelset",
                                                 "advection": "semi_lagrangian"}))),
    ("resolution_array", edit(base_2d, ("/domain/resolution", [16, 16]))),
    ("resolution_array_float_integral", edit(base_3d, ("/domain/resolution", [8, 16.0, 8]))),
    ("integral_float_count", edit(base_2d, ("/time", {"frames": 2.0}))),
    ("sphere_in_2d", edit(base_2d, ("/regions/0/shape/type", "sphere"))),
    ("mode_circle", edit(base_2d, ("/regions/0/shape/mode", {"n": 2, "amplitude": -0.5}))),
    ("mode_sphere_with_axis", edit(base_3d, ("/regions/1/shape/mode", {
        "n": 64, "amplitude": 0.01, "axis": [0, 2, 0]}))),
    ("ellipse_rotated", edit(base_2d, ("/regions/0/shape", {
        "type": "ellipse", "center": [0.5, 0.5], "semi_axes": [0.1, 0.2],
        "rotation": {"degrees": -30}}))),
    ("ellipsoid_in_2d", edit(base_2d, ("/regions/0/shape", {
        "type": "ellipsoid", "center": [0.5, 0.5], "semi_axes": [0.1, 0.2]}))),
    ("ellipsoid_rotated_3d", edit(base_3d, ("/regions/1/shape", {
        "type": "ellipsoid", "center": [0.5, 0.5, 0.5], "semi_axes": [0.1, 0.2, 0.15],
        "rotation": {"degrees": 45, "axis": [1, 1, 0]}}))),
    ("schema_any_value", edit(base_2d, ("/$schema", 42))),
    ("comment_string", edit(base_2d, ("/$comment", "what it shows"))),
    ("emitter", edit(base_2d, ("/emitters", [EMITTER]))),
    ("emitter_of_a_radius_range_on_a_line", edit(base_2d, ("/emitters", [
        dict(EMITTER, radius=[0.07, 0.09], box={"min": [0.3, 0.2], "max": [0.7, 0.2]},
             start=0.5, stop=1.0)]))),
    ("intersection_of_a_disc_and_a_half_plane", edit(base_2d, ("/regions/0/shape", {
        "type": "intersection", "shapes": [
            {"type": "circle", "center": [0.5, 0.5], "radius": 0.2},
            {"type": "halfspace", "point": [0.6, 0.5], "normal": [1, 0]}]}))),
    ("source", edit(base_3d, ("/sources", [SOURCE]))),
    ("interfacial_flow_defaults", edit(base_2d, ("/interfacial_flow", {}))),
    ("interfacial_flow_every_key", edit(base_3d, ("/interfacial_flow", {
        "thickness": 5e-7, "surfactant": 2e-6, "spacing": 0.25}))),
    ("source_from_a_side_for_a_while", edit(base_3d, ("/sources", [
        dict(SOURCE, side="x-", centre=[1.0, 0.5], start=0.01, stop=0.05)]))),
    ("comment_lines", edit(base_2d, ("/$comment", ["line one", "line two"]))),
    ("every_top_level_key", edit(base_2d, ("/$schema", "x.json"), ("/name", "a.b-c_D9"), ("/seed", 0),
                                 ("/gravity", [0, 0]), ("/surface_tension", 0),
                                 ("/boundary", {"x-": "open", "x+": "wall_free_slip",
                                                "y-": "wall_no_slip", "y+": "open"}),
                                 ("/output", {"folder": "", "prefix": "p",
                                              "grids": {"surface": False, "regions": True,
                                                        "velocity": True, "particles": False}}))),
    ("particles_with_mlsls", edit(base_2d, ("/output", {"grids": {"particles": True}}),
                                  ("/method", {"tracker": "mlsls"}))),
    ("particles_with_the_default_tracker", edit(base_2d, ("/output", {"grids": {"particles": True}}))),
    ("no_regions", edit(base_2d, ("/regions",))),
    ("union_of_one_and_box", edit(base_2d, ("/regions/0/shape", {
        "type": "union", "shapes": [{"type": "box", "min": [0.2, 0.2], "max": [0.4, 0.6]}]}))),
    ("halfspace_unnormalised", edit(base_2d, ("/regions/0/shape", {
        "type": "halfspace", "point": [0.5, 0.5], "normal": [0, -3]}))),
    ("velocity_prescribed_2d", edit(base_2d, ("/velocity", {"prescribed": {
        "x": "-sin(pi*x)^2 * sin(2*pi*y) * cos(pi*t/8)", "y": "sin(_pi*y)^2 * sin(2*_pi*x)"}}))),
    ("velocity_initial_3d", edit(base_3d, ("/velocity", {"initial": {"z": "x > 0.5 ? 1 : -_e"}}))),
    ("velocity_empty", edit(base_2d, ("/velocity", {}))),
    ("nested_difference_3d", edit(base_3d, ("/regions/0/shape/shapes/0", {
        "type": "union", "shapes": [
            {"type": "halfspace", "point": [0, 1, 0], "normal": [0, 1, 0]},
            {"type": "box", "min": [0.1, 1.0, 0.1], "max": [0.3, 1.4, 0.3]}]}))),
]


class SchemaDocument(unittest.TestCase):
    def test_schema_is_a_valid_draft_2020_12_schema(self):
        jsonschema.Draft202012Validator.check_schema(VALIDATOR.schema)


class ConfigFiles(unittest.TestCase):
    """(a) and (b): the scenes shipped in configs/."""

    def test_there_are_config_files(self):
        self.assertTrue(scene_files(), f"no *.json scene under {CONFIGS}")

    def test_config_files_match_the_schema(self):
        for path in scene_files():
            with self.subTest(file=str(path.relative_to(CONFIGS))):
                with open(path, encoding="utf-8") as f:
                    document = json.load(f)
                errors = schema_errors(document)
                self.assertEqual(errors, [], f"{path}: schema errors:\n  " + "\n  ".join(errors))
                if isinstance(document, dict) and "$schema" in document:
                    target = (path.parent / document["$schema"]).resolve()
                    self.assertEqual(target, SCHEMA_PATH.resolve(),
                                     f"{path}: \"$schema\" points at {target}, not at the schema")

    def test_config_files_pass_bubblesim_validate(self):
        for path in scene_files():
            with self.subTest(file=str(path.relative_to(CONFIGS))):
                code, err = run_validate(path)
                self.assertEqual(code, EXIT_OK, f"bubblesim validate {path} exited {code}: {err}")


class Documents(unittest.TestCase):
    """(c): generated documents that the schema and the parser must judge alike."""

    @classmethod
    def setUpClass(cls):
        cls._tmp = tempfile.TemporaryDirectory(prefix="bubblesim_schema_")
        cls.folder = pathlib.Path(cls._tmp.name)

    @classmethod
    def tearDownClass(cls):
        cls._tmp.cleanup()

    def write(self, name, document):
        path = self.folder / f"{name}.json"
        path.write_text(json.dumps(document, indent=2) + "\n", encoding="utf-8")
        return path

    def test_bad_documents_are_rejected_by_both(self):
        for name, document, expected in BAD_DOCUMENTS:
            with self.subTest(document=name):
                path = self.write("bad_" + name, document)
                self.assertNotEqual(schema_errors(document), [],
                                    f"{path}: the schema accepts it, the parser should not")
                code, err = run_validate(path)
                self.assertEqual(code, EXIT_BAD_SCENE,
                                 f"{path}: bubblesim validate exited {code}, expected 65: {err}")
                self.assertIn(expected, err, f"{path}: unexpected error message")

    def test_good_documents_are_accepted_by_both(self):
        for name, document in GOOD_DOCUMENTS:
            with self.subTest(document=name):
                path = self.write("good_" + name, document)
                errors = schema_errors(document)
                self.assertEqual(errors, [], f"{path}: schema errors:\n  " + "\n  ".join(errors))
                code, err = run_validate(path)
                self.assertEqual(code, EXIT_OK, f"{path}: bubblesim validate exited {code}: {err}")

    def test_integral_float_resolution_is_an_integer_to_both(self):
        # JSON Schema cannot tell 16 from 16.0; the parser takes an integral float as an integer.
        document = edit(base_2d, ("/domain/resolution", 16.0))
        path = self.write("resolution_float", document)
        self.assertEqual(schema_errors(document), [])
        code, err = run_validate(path)
        self.assertEqual(code, EXIT_OK, err)


def main():
    global CONFIGS, BUBBLESIM, SCHEMA_PATH, VALIDATOR
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    CONFIGS = pathlib.Path(sys.argv[1])
    BUBBLESIM = os.path.abspath(sys.argv[2])
    SCHEMA_PATH = CONFIGS / "schema" / "scene.schema.json"
    if not os.access(BUBBLESIM, os.X_OK):
        print(f"test_schema: {BUBBLESIM} is not an executable", file=sys.stderr)
        return 2
    with open(SCHEMA_PATH, encoding="utf-8") as f:
        schema = json.load(f)
    VALIDATOR = jsonschema.Draft202012Validator(schema)

    suite = unittest.defaultTestLoader.loadTestsFromModule(sys.modules[__name__])
    result = unittest.TextTestRunner(verbosity=2, stream=sys.stdout).run(suite)

    print("\nscene schema summary")
    print(f"  schema:          {SCHEMA_PATH}")
    print(f"  bubblesim:       {BUBBLESIM}")
    print(f"  config files:    {len(scene_files())} (schema + bubblesim validate)")
    print(f"  bad documents:   {len(BAD_DOCUMENTS)} (must be rejected by both, exit 65)")
    print(f"  good documents:  {len(GOOD_DOCUMENTS)} (must be accepted by both)")
    print(f"  known drift:     {len(result.expectedFailures)} expected failure(s)")
    problems = len(result.failures) + len(result.errors) + len(result.unexpectedSuccesses)
    if result.wasSuccessful():
        print(f"  result:          OK ({result.testsRun} tests)")
        return 0
    print(f"  result:          FAILED ({problems} problem(s) in {result.testsRun} tests)")
    for test, _ in result.failures + result.errors:
        print(f"    - {test.id()}")
    for test in result.unexpectedSuccesses:
        print(f"    - {test.id()} passed unexpectedly: the known drift is gone, drop the decorator")
    return 1


if __name__ == "__main__":
    sys.exit(main())
