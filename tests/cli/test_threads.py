#!/usr/bin/env python3
"""--threads N through the real CLI: the software device renders with N
threads (counted, as an independent witness, among the process's own threads:
llvmpipe names each of its render threads "llvmpipe-K"), --stats-json reports
N, the default is every core the process may run on, and the image does not
depend on the count.

Usage: test_threads.py RAYTRACE SCENES_DIR
"""
import json
import os
import subprocess
import sys
import tempfile
import time
import unittest

RAYTRACE = SCENES = None


def read(path, mode="r"):
    with open(path, mode) as f:
        return f.read()


def render(out, args, env=None, affinity=None):
    """Runs a render in `out`; returns (exit code, stderr, stats, most llvmpipe threads seen at once)."""
    environment = dict(os.environ, SOURCE_DATE_EPOCH="0")
    environment.pop("LP_NUM_THREADS", None)
    environment.update(env or {})
    stats = os.path.join(out, "stats.json")
    argv = [RAYTRACE, "render", os.path.join(SCENES, "mesh_knot.json"), "--quiet", "--width", "320",
            "--height", "180", "-o", "out.png", "--stats-json", stats, *args]
    process = subprocess.Popen(argv, cwd=out, env=environment, stderr=subprocess.PIPE, text=True,
                               preexec_fn=(lambda: os.sched_setaffinity(0, affinity)) if affinity else None)
    most = 0
    while process.poll() is None:
        try:
            tasks = os.listdir(f"/proc/{process.pid}/task")
        except (FileNotFoundError, ProcessLookupError):
            break  # the process has gone
        names = []
        for t in tasks:
            try:
                names.append(read(f"/proc/{process.pid}/task/{t}/comm").strip())
            except (FileNotFoundError, ProcessLookupError):
                pass  # a short-lived thread (the device's, a loader's) ended since the listing
        most = max(most, sum(1 for n in names if n.startswith("llvmpipe-")))
        time.sleep(0.005)
    err = process.stderr.read()
    process.stderr.close()
    process.wait()
    facts = json.loads(read(stats)) if process.returncode == 0 else None
    return process.returncode, err, facts, most


def cpu_device(facts):
    return facts is not None and "llvmpipe" in facts["device"]


class Threads(unittest.TestCase):
    def test_the_count_reaches_the_device_and_the_statistics(self):
        for n in (1, 3):
            with self.subTest(threads=n), tempfile.TemporaryDirectory() as out:
                code, err, facts, seen = render(out, ["--threads", str(n)])
                self.assertEqual(code, 0, err)
                self.assertTrue(cpu_device(facts), facts)
                self.assertEqual(facts["threads"], n)
                self.assertEqual(seen, n, "llvmpipe threads seen during the render")

    def test_the_option_beats_lp_num_threads(self):
        with tempfile.TemporaryDirectory() as out:
            code, err, facts, seen = render(out, ["--threads", "2"], env={"LP_NUM_THREADS": "5"})
            self.assertEqual(code, 0, err)
            self.assertEqual((facts["threads"], seen), (2, 2))

    def test_the_default_is_every_core_the_process_may_use(self):
        cores = sorted(os.sched_getaffinity(0))
        with tempfile.TemporaryDirectory() as out:
            code, err, facts, seen = render(out, [])
            self.assertEqual(code, 0, err)
            self.assertEqual((facts["threads"], seen), (len(cores), len(cores)))
        # Confined to one core (taskset, a container, Slurm's --cpus-per-task): one thread.
        with tempfile.TemporaryDirectory() as out:
            code, err, facts, seen = render(out, [], affinity={cores[0]})
            self.assertEqual(code, 0, err)
            self.assertEqual((facts["threads"], seen), (1, 1))

    def test_the_image_does_not_depend_on_the_count(self):
        images = []
        for n in (1, 2):
            with tempfile.TemporaryDirectory() as out:
                code, err, _, _ = render(out, ["--threads", str(n)])
                self.assertEqual(code, 0, err)
                images.append(read(os.path.join(out, "out.png"), "rb"))
        self.assertEqual(images[0], images[1])

    def test_out_of_range_is_a_usage_error(self):
        with tempfile.TemporaryDirectory() as out:
            code, err, _, _ = render(out, ["--threads", "0"])
            self.assertEqual(code, 2)
            self.assertIn("--threads", err)


if __name__ == "__main__":
    RAYTRACE, SCENES = sys.argv[1:3]
    unittest.main(argv=sys.argv[:1], verbosity=2)
