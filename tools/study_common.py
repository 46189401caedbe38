"""What the study scripts of tools/ share: a timed run of the binary and the machine line."""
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
