"""Watching a raytrace process from outside, for the tests that signal it:
whether it catches a signal yet, and whether its render is under way.
Shared by tests/faults/test_faults.py and tests/docs/check_docs.py."""

import os
import signal
import time


# CPU seconds the device's worker threads must have spent before a test counts
# the render as under way. Reading the scene, building its BVH and compiling the
# pipeline run on the main thread, and with a cold shader cache (a fresh CI
# machine) they outlast any fixed wait: a signal sent then stops the render
# before its first tile, which is not what these tests are about.
RENDERING_CPU_SECONDS = 0.5


def rendering(process, cpu_seconds=RENDERING_CPU_SECONDS, timeout=120):
    """Waits until threads other than the main one have used `cpu_seconds`:
    True then, False if the process ended (or `timeout` passed) first."""
    ticks_per_second = os.sysconf("SC_CLK_TCK")
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline and process.poll() is None:
        ticks = 0
        try:
            tasks = os.listdir(f"/proc/{process.pid}/task")
        except FileNotFoundError:  # the process ended meanwhile
            return False
        for task in tasks:
            if int(task) == process.pid:
                continue
            try:
                with open(f"/proc/{process.pid}/task/{task}/stat", encoding="ascii") as f:
                    fields = f.read().rsplit(")", 1)[1].split()
            except FileNotFoundError:  # the thread ended meanwhile
                continue
            ticks += int(fields[11]) + int(fields[12])  # utime, stime (fields 14 and 15 of stat)
        if ticks >= cpu_seconds * ticks_per_second:
            return True
        time.sleep(0.05)
    return False


def wait_until_rendering(process, timeout=120):
    """Returns once threads other than the main one have used RENDERING_CPU_SECONDS."""
    if not rendering(process, timeout=timeout):
        raise AssertionError("the render never got under way")


def catches(pid, signum=signal.SIGINT):
    """Whether process `pid` has a handler for `signum` installed yet."""
    with open(f"/proc/{pid}/status", encoding="ascii") as f:
        caught = next(line for line in f if line.startswith("SigCgt:"))
    return int(caught.split()[1], 16) & (1 << (signum - 1)) != 0
