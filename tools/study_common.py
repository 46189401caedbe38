"""What the study scripts of tools/ share: a timed run of the binary, the machine line, the
volume of a scene region with its split-off pieces, and the arguments, loop and table of a study
over trackers, resolutions and --variant edits."""
import csv
import json
import os
import platform
import subprocess
import time


def timed_run(command, max_seconds):
    """Runs `command`; returns (failure status or None, wall seconds)."""
    start = time.monotonic()
    try:
        done = subprocess.run(command, capture_output=True, text=True, timeout=max_seconds)
    except subprocess.TimeoutExpired:
        return f"skipped: longer than {max_seconds:g} s", max_seconds
    wall = time.monotonic() - start
    if done.returncode != 0:
        last = (done.stderr.strip().splitlines() or [""])[-1]
        return f"failed (exit {done.returncode}): {last[:200]}", wall
    return None, wall


def machine_description():
    model = platform.processor() or "unknown CPU"
    try:
        with open("/proc/cpuinfo") as f:
            model = next(l.split(":", 1)[1].strip() for l in f if l.startswith("model name"))
    except (OSError, StopIteration):
        pass
    return f"{os.cpu_count()}-core {model}, CPU backend"


def family_volumes(rows, report):
    """Volume per scene region of one frame's report rows, with the regions split from it
    (the topology stage names them <region>.<n> and gives each a "parent", docs/method.md §4 step 4):
    the volume of what the scene called that region, wherever its pieces went."""
    parent = {r["name"]: r.get("parent") for f in report["frames"] for r in f["regions"]}
    volumes = {}
    for r in rows:
        name = r["name"]
        while parent.get(name):
            name = parent[name]
        volumes[name] = volumes.get(name, 0.0) + r["volume"]
    return volumes


def add_variant_study_arguments(parser, default_frames, default_out):
    """The arguments of a study over trackers x resolutions x --variant edits."""
    parser.add_argument("binary")
    parser.add_argument("--trackers", default="mlsls,levelset")
    parser.add_argument("--resolutions", default="128")
    parser.add_argument("--frames", default=default_frames)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--set", action="append", default=[], dest="sets")
    parser.add_argument("--variant", action="append", default=[], dest="variants",
                        help="NAME:/ptr=value;/ptr=value (repeatable): runs with these edits too")
    parser.add_argument("--label", default="study")
    parser.add_argument("--out", default=default_out)


def run_variant_study(args, study, folder):
    """Rows of study(binary, tracker, resolution, frames, threads, sets, folder, variant) for the
    variant "base" (args.sets only) and each --variant (its edits added), every tracker and
    resolution."""
    frames = [int(f) for f in args.frames.split(",")]
    variants = [("base", [])]
    for v in args.variants:
        name, _, edits = v.partition(":")
        variants.append((name, [e for e in edits.split(";") if e]))
    rows = []
    for name, edits in variants:
        for tracker in args.trackers.split(","):
            for resolution in (int(r) for r in args.resolutions.split(",")):
                rows += study(args.binary, tracker, resolution, frames, args.threads,
                              args.sets + edits, folder, name)
    return rows


def write_study_table(rows, keys, args, stem, cell_width=None):
    """Prints the machine line and the rows as a table (cells cut to cell_width), and writes
    <out>/<stem>_<label>.csv."""
    print(f"# {machine_description()}, {args.threads} thread(s); --set {' '.join(args.sets)}")
    print(" | ".join(keys))
    for r in rows:
        print(" | ".join(str(r.get(k, ""))[:cell_width] for k in keys))
    os.makedirs(args.out, exist_ok=True)
    path = os.path.join(args.out, f"{stem}_{args.label}.csv")
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=keys)
        writer.writeheader()
        writer.writerows(rows)
    print(f"wrote {path}")


def run_study_scene(binary, scene, out, tracker, resolution, last_frame, threads, sets):
    """Runs `scene` with the tracker, the resolution (a JSON array text) and the --set edits,
    frames 1 to last_frame; returns (failure status or None, wall seconds, report.json, with no
    frames where the run wrote none)."""
    command = [binary, "run", scene, "--out", out, "--threads", str(threads),
               "--frames", f"1-{last_frame}", "--set", f'/method/tracker="{tracker}"',
               "--set", f"/domain/resolution={resolution}"]
    for s in sets:
        command += ["--set", s]
    failure, wall = timed_run(command, 3600)
    try:
        with open(os.path.join(out, "report.json")) as f:
            report = json.load(f)
    except (OSError, ValueError):
        report = {"frames": []}
    return failure, wall, report


def frame_rows_study(scene, resolution_text, rows_of):
    """A study for run_variant_study: runs `scene` at resolution_text(resolution) and returns
    rows_of(report, frames, common), each row with the run's wall seconds, and a row of its own
    for a run that failed (measured on the frames it wrote)."""
    def study(binary, tracker, resolution, frames, threads, sets, folder, variant="base"):
        out = os.path.join(folder, f"{variant}_{tracker}_{resolution}")
        failure, wall, report = run_study_scene(binary, scene, out, tracker,
                                                resolution_text(resolution), max(frames),
                                                threads, sets)
        common = {"variant": variant, "tracker": tracker, "resolution": resolution}
        rows = rows_of(report, frames, common)
        for r in rows:
            r["wall_s"] = f"{wall:.1f}"
        if failure:
            rows.append(dict(common, status=failure, wall_s=f"{wall:.1f}"))
        return rows
    return study
