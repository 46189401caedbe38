#!/usr/bin/python3
"""Regression scenes with stored results (issue #14): a refactor that changes results fails here.

    /usr/bin/python3 tests/regression/test_regression.py <path/to/bubblesim> [options]
    /usr/bin/python3 tools/regression_update.py <path/to/bubblesim> [scene ...]   # regenerate

Every scene in tests/regression/scenes/NN_name.json is run (CPU backend, --threads 2, only the
last frame written) into a temporary folder, and its last frame is compared with the stored
result in tests/regression/expected/:

- NN_name.npz: every level-set grid of the last frame file (`surface` and one per region),
  copied dense over the domain's cells (float32, exactly as written: inactive voxels hold
  their sign-flood-filled ±background);
- NN_name.json: per-frame region volumes from report.json, the substeps per frame, the
  grids' metadata, the scene hash and the bubblesim version that wrote them.

What is compared, and the tolerances:

- φ: max |Δφ| / dx over the narrow band, the voxels that are active (|φ| < background = 3·dx)
  in the stored or the new grid, must be <= PHI_TOL_DX = 1e-5. Voxels outside the band in
  both are compared too: a sign flip there (a region that appeared or vanished) counts as
  |Δφ| = 2·background. Active voxels outside the domain, a grid missing or added, a changed
  background, voxel size or region metadata fail as well.
- Volumes: every region's volume at every frame of report.json, relative difference
  <= VOLUME_RTOL = 1e-6.
- The run itself: it must exit 0 with status "complete" and as many frames as stored.

Why so tight: measured when the scenes were added (tests/regression/README.md), every scene
gave bit-identical grids and volumes with --threads 1, 2, 3 and 4 and from run to run (the code
aims to be deterministic across thread counts). So any difference is a change of the code or
of the compiler's floating-point rounding (another compiler, other flags, FMA contraction).
1e-5·dx is far below what a change of method produces (a 1% change of one scene value moves φ
by 0.02-0.03·dx) and is 40-300 float32 ulps of a band value (an ulp of 3·dx is about
2.4e-7·dx): room for rounding only. tools/regression_update.py refuses to store a result that
differs between 1 and 2 threads beyond these tolerances, so a change that makes the code
thread-dependent is noticed there too.

A failure prints, per scene, each grid over tolerance (max |Δφ| in dx, the voxel and world
position where it is largest, the stored and new values there, how many band voxels exceed
the tolerance) and each region volume over tolerance (first and worst frame). If the change is
intended, regenerate with tools/regression_update.py and write the decision into that commit's
message (tests/regression/README.md).

The runs set OMP_WAIT_POLICY=passive (unless it is set already): with spinning idle threads a
loaded machine made the scenes 5-20 times slower, and it changes no result.

Options: --threads N (default 2), --only NN (a scene number or name; repeatable), --keep DIR
(keep the runs' outputs under DIR), --update (what tools/regression_update.py does).
Needs /usr/bin/python3 with numpy and pyopenvdb (Debian's python3-openvdb).
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

try:
    import numpy as np
    import pyopenvdb as vdb
except ImportError as error:  # pragma: no cover - reported at start
    np = vdb = None
    IMPORT_ERROR = error

HERE = os.path.dirname(os.path.abspath(__file__))
SCENES = os.path.join(HERE, "scenes")
EXPECTED = os.path.join(HERE, "expected")

PHI_TOL_DX = 1e-5     # max |Δφ| over the narrow band, in units of dx
VOLUME_RTOL = 1e-6    # relative difference of every region volume at every frame
MAX_STORED_BYTES = 2 * 1024 * 1024  # the whole expected/ folder
RUN_TIMEOUT_S = 120   # one scene


def scene_files():
    return sorted(n for n in os.listdir(SCENES)
                  if n.endswith(".json") and n[:2].isdigit() and n[2] == "_")


def scene_id(name):
    return os.path.splitext(name)[0]


def run_scene(binary, scene_name, out, threads):
    """Runs one scene into out; returns (report, resolved scene, seconds)."""
    with open(os.path.join(SCENES, scene_name)) as f:
        frames = json.load(f)["time"]["frames"]
    command = [binary, "run", os.path.join(SCENES, scene_name), "--out", out,
               "--backend", "cpu", "--threads", str(threads), "--frames", f"{frames}-{frames}"]
    # Idle OpenMP threads sleep instead of spinning: on a loaded machine (ctest -j, shared CI
    # cores) spinning made a 0.3 s scene take 5-13 s with 2 threads. Scheduling only, no results.
    env = dict(os.environ)
    env.setdefault("OMP_WAIT_POLICY", "passive")
    start = time.monotonic()
    proc = subprocess.run(command, capture_output=True, text=True, timeout=RUN_TIMEOUT_S, env=env)
    seconds = time.monotonic() - start
    if proc.returncode != 0:
        raise RuntimeError(f"{' '.join(command)} exited {proc.returncode}:\n{proc.stderr}")
    with open(os.path.join(out, "report.json")) as f:
        report = json.load(f)
    with open(os.path.join(out, "scene.resolved.json")) as f:
        resolved = json.load(f)
    if report.get("status") != "complete" or len(report["frames"]) != frames:
        raise RuntimeError(f"{scene_name}: status {report.get('status')!r}, "
                           f"{len(report['frames'])} of {frames} frames")
    return report, resolved, seconds


def read_result(out, report, resolved):
    """The run's last frame and volumes: (grids {name: dense float32}, info dict)."""
    domain = resolved["domain"]
    resolution = list(domain["resolution"]) + [1] * (3 - len(domain["resolution"]))
    last = report["frames"][-1]
    path = last["file"]
    if not os.path.isabs(path):
        path = os.path.join(out, os.path.basename(path))
    grids, file_meta = vdb.readAll(path)
    dense, grid_info, outside = {}, {}, {}
    dx = None
    for grid in grids:
        if not isinstance(grid, vdb.FloatGrid):
            continue  # the level sets; `vel` is not written by these scenes
        values = np.zeros(resolution, dtype=np.float32)
        grid.copyToArray(values, ijk=(0, 0, 0))
        dense[grid.name] = values
        lo, hi = grid.evalActiveVoxelBoundingBox()
        if grid.activeVoxelCount() > 0 and (min(lo) < 0 or
                                            any(h >= r for h, r in zip(hi, resolution))):
            outside[grid.name] = [list(lo), list(hi)]
        meta = {k: grid[k] for k in ("region_id", "phase") if k in grid}
        grid_info[grid.name] = {"background": float(grid.background),
                                "class": str(grid.gridClass), **meta}
        dx = grid.transform.voxelSize()[0]
    volumes = [{r["name"]: r["volume"] for r in frame["regions"]} for frame in report["frames"]]
    info = {
        "scene": resolved["name"],
        "scene_hash": report["scene"].get("hash") if isinstance(report.get("scene"), dict)
        else None,
        "bubblesim_version": file_meta.get("bubblesim_version"),
        "frame": last["frame"],
        "time": last["time"],
        "dx": dx,
        "resolution": resolution,
        "grids": grid_info,
        "volumes": volumes,
        "substeps": [frame["substeps"] for frame in report["frames"]],
        "outside_domain": outside,
    }
    return dense, info


def compare(expected_grids, expected_info, grids, info):
    """Differences over tolerance as lines of text (empty: equal within tolerance), and the
    largest errors seen ({"phi_dx": ..., "volume_rel": ...}) for the summary."""
    problems = []
    worst = {"phi_dx": 0.0, "volume_rel": 0.0}
    dx = expected_info["dx"]
    if info["dx"] is None or abs(info["dx"] - dx) > 1e-12 * dx:
        problems.append(f"voxel size {info['dx']} != stored {dx}")
        return problems, worst
    for name in sorted(set(expected_grids) | set(grids)):
        if name not in grids:
            problems.append(f"grid {name!r}: missing from the new frame file")
            continue
        if name not in expected_grids:
            problems.append(f"grid {name!r}: new, not in the stored result")
            continue
        e_info, n_info = expected_info["grids"][name], info["grids"][name]
        for key in sorted(set(e_info) | set(n_info)):
            if e_info.get(key) != n_info.get(key):
                problems.append(f"grid {name!r}: {key} {n_info.get(key)!r} != stored "
                                f"{e_info.get(key)!r}")
        if name in info["outside_domain"]:
            lo, hi = info["outside_domain"][name]
            problems.append(f"grid {name!r}: active voxels outside the domain, bbox {lo}..{hi}")
        old, new = expected_grids[name], grids[name]
        if old.shape != new.shape:
            problems.append(f"grid {name!r}: shape {new.shape} != stored {old.shape}")
            continue
        background = e_info["background"]
        band = (np.abs(old) < background) | (np.abs(new) < background)
        error = np.abs(new.astype(np.float64) - old.astype(np.float64)) / dx
        # Outside the band in both, values are ±background: a sign flip is an error of 2·bg.
        worst_ijk = np.unravel_index(np.argmax(error), error.shape)
        max_error = float(error[worst_ijk])
        worst["phi_dx"] = max(worst["phi_dx"], max_error)
        if max_error > PHI_TOL_DX:
            over = int(np.count_nonzero(error > PHI_TOL_DX))
            in_band = int(np.count_nonzero(band))
            flips = int(np.count_nonzero((error > PHI_TOL_DX) & ~band))
            origin = expected_info.get("origin", [0.0, 0.0, 0.0])
            world = [o + (i + 0.5) * dx for o, i in zip(origin, worst_ijk)]
            ijk = tuple(int(i) for i in worst_ijk)
            problems.append(
                f"grid {name!r}: max |Δφ| = {max_error:.3g} dx (tolerance {PHI_TOL_DX:g} dx) at "
                f"ijk {ijk}, world ({', '.join(f'{w:.4f}' for w in world[:len(origin)])}): "
                f"stored {old[worst_ijk] / dx:+.6f} dx, new {new[worst_ijk] / dx:+.6f} dx; "
                f"{over - flips} of {in_band} band voxels over tolerance"
                + (f", {flips} sign flips outside the band" if flips else ""))
    old_v, new_v = expected_info["volumes"], info["volumes"]
    if len(old_v) != len(new_v):
        problems.append(f"report: {len(new_v)} frames != stored {len(old_v)}")
    else:
        names = sorted(set().union(*old_v, *new_v), key=lambda n: (n not in old_v[0], n))
        for region in names:
            bad, largest = [], (0.0, 0)
            for frame, (o, n) in enumerate(zip(old_v, new_v), 1):
                if (region in o) != (region in n):  # one run has the region, the other not
                    bad.append((frame, float("inf"), o.get(region), n.get(region)))
                    continue
                if region not in o:  # not yet split off, or merged away, in both
                    continue
                rel = abs(n[region] - o[region]) / max(abs(o[region]), 1e-300)
                worst["volume_rel"] = max(worst["volume_rel"], rel)
                largest = max(largest, (rel, frame))
                if rel > VOLUME_RTOL:
                    bad.append((frame, rel, o[region], n[region]))
            if bad:
                first = bad[0]
                rel, frame = largest
                problems.append(
                    f"volume {region!r}: over tolerance {VOLUME_RTOL:g} in {len(bad)} of "
                    f"{len(old_v)} frames; first frame {first[0]}: stored {first[2]!r}, new "
                    f"{first[3]!r}; worst frame {frame}: relative {rel:.3g}")
    if expected_info.get("substeps") != info.get("substeps") and problems:
        problems.append(f"(substeps per frame {info.get('substeps')}, stored "
                        f"{expected_info.get('substeps')})")
    return problems, worst


def load_expected(sid):
    json_path = os.path.join(EXPECTED, sid + ".json")
    npz_path = os.path.join(EXPECTED, sid + ".npz")
    if not (os.path.isfile(json_path) and os.path.isfile(npz_path)):
        return None, None
    with open(json_path) as f:
        info = json.load(f)
    with np.load(npz_path) as data:
        grids = {key[len("grid:"):]: data[key] for key in data.files if key.startswith("grid:")}
    return grids, info


def provenance(binary, report):
    """Where a stored result came from (not compared): machine, compiler, source commit."""
    machine = report.get("machine", {})
    made = {k: machine.get(k) for k in ("cpu", "os", "bubblesim_version")}
    cache = os.path.join(os.path.dirname(binary), "CMakeCache.txt")
    if os.path.isfile(cache):
        with open(cache) as f:
            entries = dict(line.strip().split("=", 1) for line in f
                           if "=" in line and not line.startswith(("#", "//")))
        compiler = entries.get("CMAKE_CXX_COMPILER:FILEPATH") or entries.get(
            "CMAKE_CXX_COMPILER:STRING")
        try:
            version = subprocess.run([compiler, "--version"], capture_output=True, text=True,
                                     timeout=10).stdout.splitlines()[0]
        except (OSError, IndexError, TypeError, subprocess.TimeoutExpired):
            version = compiler
        made["compiler"] = version
        made["build_type"] = entries.get("CMAKE_BUILD_TYPE:STRING")
    root = os.path.dirname(os.path.dirname(HERE))
    try:
        commit = subprocess.run(["git", "-C", root, "rev-parse", "--short", "HEAD"],
                                capture_output=True, text=True, check=True).stdout.strip()
        changed = subprocess.run(["git", "-C", root, "status", "--porcelain", "--", "core", "cpu",
                                  "cuda", "apps", "CMakeLists.txt"],
                                 capture_output=True, text=True, check=True).stdout.strip()
        made["source_commit"] = commit + (" with uncommitted source changes" if changed else "")
    except (OSError, subprocess.CalledProcessError):
        pass
    return made


def dump_compact(value, indent=0):
    """JSON with every object or array of plain values on one line (one line per frame)."""
    pad = " " * (indent + 1)
    if isinstance(value, dict) and any(isinstance(v, (dict, list)) for v in value.values()):
        items = [f"{pad}{json.dumps(k)}: {dump_compact(v, indent + 1)}" for k, v in value.items()]
        return "{\n" + ",\n".join(items) + "\n" + " " * indent + "}"
    if isinstance(value, list) and any(isinstance(v, (dict, list)) for v in value):
        items = [pad + dump_compact(v, indent + 1) for v in value]
        return "[\n" + ",\n".join(items) + "\n" + " " * indent + "]"
    return json.dumps(value)


def store_expected(sid, grids, info, resolved, seconds, made):
    os.makedirs(EXPECTED, exist_ok=True)
    origin = list(resolved["domain"].get("origin", [0.0] * resolved["dimension"]))
    stored = {k: v for k, v in info.items() if k != "outside_domain"}
    stored["origin"] = origin
    stored["note"] = ("written by tools/regression_update.py; the grids are in " + sid + ".npz "
                      "(dense float32 over the domain's cells, key grid:<name>); volumes[f] are "
                      "the region volumes of frame f + 1 in report.json")
    stored["generated_by"] = dict(made, run_seconds=round(seconds, 2))
    np.savez_compressed(os.path.join(EXPECTED, sid + ".npz"),
                        **{"grid:" + name: values for name, values in grids.items()})
    with open(os.path.join(EXPECTED, sid + ".json"), "w") as f:
        f.write(dump_compact(stored) + "\n")


def stored_bytes():
    return sum(os.path.getsize(os.path.join(EXPECTED, n)) for n in os.listdir(EXPECTED))


def select(only):
    names = scene_files()
    if not only:
        return names
    chosen = [n for n in names if any(o == scene_id(n) or (o.isdigit() and int(o) == int(n[:2]))
                                      for o in only)]
    if not chosen:
        sys.exit(f"no scene matches {only}; scenes: {', '.join(map(scene_id, names))}")
    return chosen


def self_check():
    """The comparison flags a change of twice the tolerances (in the first stored scene)."""
    sid = next((scene_id(n) for n in scene_files()
                if os.path.isfile(os.path.join(EXPECTED, scene_id(n) + ".npz"))), None)
    if sid is None:
        return []
    grids, info = load_expected(sid)
    name = "surface" if "surface" in grids else sorted(grids)[0]
    moved = {k: v.copy() for k, v in grids.items()}
    band = np.argwhere(np.abs(moved[name]) < 0.5 * info["grids"][name]["background"])[0]
    moved[name][tuple(band)] += np.float32(2 * PHI_TOL_DX * info["dx"])
    grown = json.loads(json.dumps(info))
    region = next(iter(grown["volumes"][-1]))
    grown["volumes"][-1][region] *= 1 + 2 * VOLUME_RTOL
    problems, _ = compare(grids, info, moved, dict(grown, outside_domain={}))
    found = " ".join(problems)
    missed = [key for key in (f"grid {name!r}", f"volume {region!r}") if key not in found]
    return [f"self-check: the comparison missed a change of 2x the tolerance in {sid}: "
            + ", ".join(missed)] if missed else []


def check(binary, threads, only, keep):
    failures = self_check()
    total = 0.0
    if not only:
        ids = {scene_id(n) for n in scene_files()}
        stored = {os.path.splitext(n)[0] for n in os.listdir(EXPECTED)}
        for sid in sorted(ids - stored):
            failures.append(f"{sid}: no stored result (run tools/regression_update.py)")
        for sid in sorted(stored - ids):
            failures.append(f"{sid}: stored result without a scene in {SCENES}")
        size = stored_bytes()
        if size > MAX_STORED_BYTES:
            failures.append(f"expected/ holds {size} bytes, more than {MAX_STORED_BYTES}")
    for name in select(only):
        sid = scene_id(name)
        expected_grids, expected_info = load_expected(sid)
        if expected_grids is None:
            continue  # reported above
        out = os.path.join(keep, sid) if keep else tempfile.mkdtemp(prefix=f"bubblesim-{sid}-")
        try:
            if keep:
                shutil.rmtree(out, ignore_errors=True)
            report, resolved, seconds = run_scene(binary, name, out, threads)
            grids, info = read_result(out, report, resolved)
        except (RuntimeError, subprocess.TimeoutExpired, OSError) as error:
            failures.append(f"{sid}: run failed: {error}")
            print(f"{sid}: FAIL (run failed)", flush=True)
            continue
        finally:
            if not keep:
                shutil.rmtree(out, ignore_errors=True)
        total += seconds
        problems, worst = compare(expected_grids, expected_info, grids, info)
        verdict = "FAIL" if problems else "ok"
        print(f"{sid}: {verdict}  {seconds:5.1f} s  {len(grids)} grids, max |Δφ| "
              f"{worst['phi_dx']:.3g} dx, max volume rel. diff {worst['volume_rel']:.3g}",
              flush=True)
        if info.get("scene_hash") != expected_info.get("scene_hash"):
            print(f"  note: scene hash {info.get('scene_hash')} != stored "
                  f"{expected_info.get('scene_hash')} (the resolved scene changed)")
        failures += [f"{sid}: {p}" for p in problems]
    print(f"total run time {total:.1f} s with --threads {threads}")
    if failures:
        print("\nREGRESSION: results differ from tests/regression/expected/ "
              f"(tolerances |Δφ| <= {PHI_TOL_DX:g} dx in the band, volumes <= {VOLUME_RTOL:g} "
              "relative)\n  " + "\n  ".join(failures) +
              "\nIf the change is intended: tools/regression_update.py <bubblesim>, and say why "
              "in the commit message (tests/regression/README.md).", file=sys.stderr)
        return 1
    print("regression: all scenes match the stored results")
    return 0


def update(binary, only, threads=2):
    """Runs each scene with `threads` and with 1 thread, refuses a thread-dependent result,
    prints the difference from the stored result and stores the new one."""
    status = 0
    names = select(only)
    if not only:
        ids = {scene_id(n) for n in names}
        if os.path.isdir(EXPECTED):
            for n in sorted(os.listdir(EXPECTED)):
                if os.path.splitext(n)[0] not in ids:
                    os.remove(os.path.join(EXPECTED, n))
                    print(f"removed stale expected/{n}")
    for name in names:
        sid = scene_id(name)
        with tempfile.TemporaryDirectory(prefix=f"bubblesim-{sid}-") as tmp:
            runs = {}
            for n in (threads, 1):
                out = os.path.join(tmp, f"t{n}")
                report, resolved, seconds = run_scene(binary, name, out, n)
                runs[n] = read_result(out, report, resolved) + (resolved, seconds, report)
        grids, info, resolved, seconds, report = runs[threads]
        one_grids, one_info = runs[1][:2]
        info["origin"] = list(resolved["domain"].get("origin", [0.0] * resolved["dimension"]))
        problems, worst = compare(grids, info, one_grids, one_info)
        print(f"{sid}: {seconds:.1f} s with {threads} threads, {runs[1][3]:.1f} s with 1; "
              f"1 vs {threads} threads: max |Δφ| {worst['phi_dx']:.3g} dx, volumes "
              f"{worst['volume_rel']:.3g} relative")
        if info["outside_domain"]:
            print(f"  NOT STORED: active voxels outside the domain's cells, which the dense copy "
                  f"would lose: {info['outside_domain']}", file=sys.stderr)
            status = 1
            continue
        if problems:
            print("  NOT STORED: the result depends on the thread count beyond the test's "
                  "tolerances:\n    " + "\n    ".join(problems), file=sys.stderr)
            status = 1
            continue
        old_grids, old_info = load_expected(sid)
        if old_grids is None:
            print("  new scene")
        else:
            changes, worst = compare(old_grids, old_info, grids, info)
            if not changes and old_info.get("scene_hash") == info.get("scene_hash"):
                print("  unchanged within the tolerances: stored files kept as they are")
                continue
            if not changes:
                print("  unchanged within the tolerances; the scene hash changed: stored again")
            else:
                print("  CHANGED from the stored result (say why in the commit message):\n    "
                      + "\n    ".join(changes))
        store_expected(sid, grids, info, resolved, seconds, provenance(binary, report))
    print(f"expected/ now holds {stored_bytes()} bytes")
    return status


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("bubblesim")
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--only", action="append", default=[])
    parser.add_argument("--keep", help="keep the runs' outputs in this folder")
    parser.add_argument("--update", action="store_true",
                        help="regenerate expected/ (what tools/regression_update.py does)")
    args = parser.parse_args()
    if vdb is None:
        sys.exit(f"/usr/bin/python3 needs numpy and pyopenvdb: {IMPORT_ERROR}")
    binary = os.path.abspath(args.bubblesim)
    if args.update:
        return update(binary, args.only, args.threads)
    return check(binary, args.threads, args.only,
                 os.path.abspath(args.keep) if args.keep else None)


if __name__ == "__main__":
    sys.exit(main())
