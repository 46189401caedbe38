"""What the study scripts of tools/ share: a timed run of the binary, the machine line and the
volume of a scene region with its split-off pieces."""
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
