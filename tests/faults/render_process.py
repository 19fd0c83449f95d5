"""Watching a raytrace process from outside, for the tests that signal it:
whether it catches a signal yet, and whether its render is under way.
Shared by tests/faults/test_faults.py and tests/docs/check_docs.py."""

import os
import signal
import time


# A render counts as under way once its main thread sleeps (waiting for a
# tile's fence) while at least two other threads (one on a single core), the
# device's workers, gain CPU time, for STEADY_POLLS polls in a row. Reading the
# scene, building its BVH and compiling the pipeline keep the main thread busy;
# the device is created, and the BVH's subtrees built, on one other thread at a
# time. With a cold shader cache (a fresh CI machine) or a sanitizer build, all
# that outlasts any fixed wait: a signal sent then stops the render before its
# first tile, which is not what these tests are about.
POLL_SECONDS = 0.1
STEADY_POLLS = 3


def _threads(pid):
    """{tid: (state, CPU ticks)} of the process's threads; empty once it has ended."""
    threads = {}
    try:
        tasks = os.listdir(f"/proc/{pid}/task")
    except FileNotFoundError:
        return threads
    for task in tasks:
        try:
            with open(f"/proc/{pid}/task/{task}/stat", encoding="ascii") as f:
                fields = f.read().rsplit(")", 1)[1].split()
        except FileNotFoundError:  # the thread ended meanwhile
            continue
        threads[int(task)] = (fields[0], int(fields[11]) + int(fields[12]))  # state, utime + stime
    return threads


def rendering(process, timeout=120):
    """Waits until the render is under way (above): True then, False if the
    process ended (or `timeout` passed) first."""
    workers = min(2, len(os.sched_getaffinity(0)))
    deadline = time.monotonic() + timeout
    before, steady = _threads(process.pid), 0
    while time.monotonic() < deadline and process.poll() is None:
        time.sleep(POLL_SECONDS)
        now = _threads(process.pid)
        main = now.get(process.pid)
        gaining = [t for t, (_, ticks) in now.items() if t != process.pid and t in before and ticks > before[t][1]]
        steady = steady + 1 if main and main[0] in "SD" and len(gaining) >= workers else 0
        if steady >= STEADY_POLLS:
            return True
        before = now
    return False


def wait_until_rendering(process, timeout=120):
    """Returns once the render is under way (above)."""
    if not rendering(process, timeout=timeout):
        raise AssertionError("the render never got under way")


def catches(pid, signum=signal.SIGINT):
    """Whether process `pid` has a handler for `signum` installed yet."""
    with open(f"/proc/{pid}/status", encoding="ascii") as f:
        caught = next(line for line in f if line.startswith("SigCgt:"))
    return int(caught.split()[1], 16) & (1 << (signum - 1)) != 0
