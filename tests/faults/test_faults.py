"""Faults and limits, through the real CLI: a tiled image larger than one
storage buffer, bit-identical output across runs, thread counts and tile
splits, the memory preflight, a missing Vulkan driver, and Ctrl-C.

Usage: test_faults.py RAYTRACE SCENE_DIR REPO_SCENE_DIR TEST_NAME
"""

import json
import math
import os
import signal
import subprocess
import sys
import tempfile
import time
import unittest

import exr_probe

RAYTRACE = SCENES = REPO_SCENES = None


def render(args, env=None, timeout=300):
    full_env = dict(os.environ, **(env or {}))
    return subprocess.run([RAYTRACE, "render", *args], capture_output=True, text=True, timeout=timeout, env=full_env)


class BigImageInTiles(unittest.TestCase):
    def test_image_larger_than_one_storage_buffer(self):
        width, height = 4096, 2304
        # 151 MiB of RGBA float: more than lavapipe's 128 MiB maxStorageBufferRange.
        self.assertGreater(width * height * 16, 128 << 20)
        with tempfile.TemporaryDirectory() as out:
            image, stats = os.path.join(out, "big.exr"), os.path.join(out, "stats.json")
            done = render([os.path.join(SCENES, "one_sphere_big.json"), "-o", image, "--stats-json", stats])
            self.assertEqual(done.returncode, 0, done.stderr)
            with open(stats, encoding="utf-8") as f:
                # Default budget of 524288 pixels = 128 rows of 4096 per tile.
                self.assertEqual(json.load(f)["tiles"], math.ceil(height / 128))
            facts = exr_probe.stats(image)
            self.assertEqual((facts["width"], facts["height"]), (width, height))
            background = [0.05, 0.1, 0.15]
            for x, y in ((0, 0), (width - 1, 0), (0, height - 1), (width - 1, height - 1)):
                for got, want in zip(exr_probe.pixel(image, x, y), background):
                    self.assertAlmostEqual(got, want, delta=1e-7, msg=f"corner ({x}, {y})")
            # The light sits at the eye, so at the sphere's nearest point n.l = 1:
            # colour = ka * ambient + kd * intensity * 1 (ks = 0).
            centre = exr_probe.pixel(image, width // 2, height // 2)
            for got, want in zip(centre, [0.1 + 0.5, 0.2 + 0.25, 0.3 + 0.125]):
                self.assertAlmostEqual(got, want, delta=1e-5)
            # Silhouette: a ray at angle t from the axis hits iff tan t < tan(asin(1/5)).
            tan_half_y = math.tan(math.radians(15))
            limit = math.tan(math.asin(1 / 5))
            edge = height / 2 * limit / tan_half_y
            inside, outside = height // 2 + int(edge) - 3, height // 2 + int(edge) + 3
            self.assertNotAlmostEqual(exr_probe.pixel(image, width // 2, inside)[0], background[0], delta=1e-3)
            self.assertAlmostEqual(exr_probe.pixel(image, width // 2, outside)[0], background[0], delta=1e-7)


class Reproducible(unittest.TestCase):
    def test_bit_identical_across_runs_threads_and_tiles(self):
        scene = os.path.join(REPO_SCENES, "showcase.json")
        size = ["--width", "320", "--height", "180", "--max-depth", "6"]
        variants = [
            ({}, []),
            ({}, []),
            ({"LP_NUM_THREADS": "1"}, []),
            ({"LP_NUM_THREADS": "2"}, []),
            ({"LP_NUM_THREADS": "4"}, []),
            ({}, ["--tile-pixels", "1"]),           # one row per tile
            ({}, ["--tile-pixels", "7000"]),        # 21 rows: tiles that do not divide 180
            ({}, ["--tile-pixels", str(1 << 28)]),  # one tile, clamped to the device's buffer range
            ({"LP_NUM_THREADS": "3"}, ["--tile-pixels", "4000"]),
        ]
        hashes = []
        with tempfile.TemporaryDirectory() as out:
            for i, (env, flags) in enumerate(variants):
                image = os.path.join(out, f"run{i}.exr")
                done = render([scene, "-o", image, *size, *flags], env=env)
                self.assertEqual(done.returncode, 0, done.stderr)
                hashes.append((exr_probe.pixel_sha1(image), env, flags))
        for digest, env, flags in hashes[1:]:
            self.assertEqual(digest, hashes[0][0], f"pixels differ with env={env} flags={flags}")


class MemoryPreflight(unittest.TestCase):
    def test_refuses_what_does_not_fit_before_allocating(self):
        with tempfile.TemporaryDirectory() as out:
            image = os.path.join(out, "huge.exr")
            started = time.monotonic()
            # 16384^2 RGBA float is 4 GiB alone; cap the plan at 1 GiB.
            done = render([os.path.join(REPO_SCENES, "phong_spheres.json"), "-o", image,
                           "--width", "16384", "--height", "16384"], env={"RAYTRACE_MEMORY_LIMIT_MB": "1024"})
            self.assertEqual(done.returncode, 2, done.stderr)
            self.assertIn("error: image 16384x16384 needs about 7.", done.stderr)
            self.assertIn("1.00 GiB is available (RAYTRACE_MEMORY_LIMIT_MB)", done.stderr)
            self.assertEqual(os.listdir(out), [])
            # Refused before the device or any buffer exists.
            self.assertLess(time.monotonic() - started, 5)

    def test_accepts_what_fits(self):
        with tempfile.TemporaryDirectory() as out:
            image = os.path.join(out, "small.png")
            done = render([os.path.join(REPO_SCENES, "phong_spheres.json"), "-o", image, "--width", "64",
                           "--height", "48"], env={"RAYTRACE_MEMORY_LIMIT_MB": "1024"})
            self.assertEqual(done.returncode, 0, done.stderr)


class NoVulkanDriver(unittest.TestCase):
    def test_missing_driver_is_a_clear_error(self):
        with tempfile.TemporaryDirectory() as out:
            image = os.path.join(out, "x.png")
            missing = os.path.join(out, "no_such_icd.json")
            done = render([os.path.join(REPO_SCENES, "phong_spheres.json"), "-o", image],
                          env={"VK_ICD_FILENAMES": missing, "VK_DRIVER_FILES": missing})
            self.assertEqual(done.returncode, 1, done.stderr)
            lines = [l for l in done.stderr.splitlines() if l.startswith("error: ")]
            self.assertEqual(len(lines), 1, done.stderr)
            self.assertRegex(lines[0], r"no Vulkan device|VK_ERROR_INCOMPATIBLE_DRIVER|VK_ERROR_INITIALIZATION_FAILED")
            self.assertEqual(os.listdir(out), [])


SETTLE_SECONDS = 3.0


def catches_sigint(pid):
    with open(f"/proc/{pid}/status", encoding="ascii") as f:
        caught = next(line for line in f if line.startswith("SigCgt:"))
    return int(caught.split()[1], 16) & (1 << (signal.SIGINT - 1)) != 0


class Interrupt(unittest.TestCase):
    def test_sigint_stops_within_a_second_and_leaves_nothing(self):
        with tempfile.TemporaryDirectory() as out:
            image = os.path.join(out, "long.exr")
            # 64K-pixel tiles keep the two in-flight tiles the process must
            # wait for well under a second on a loaded 2-core lavapipe (the
            # default 512K tiles stopped in 0.5-0.7 s there: too little margin).
            args = [RAYTRACE, "render", os.path.join(REPO_SCENES, "showcase.json"), "-o", image,
                    "--width", "4096", "--height", "4096", "--max-depth", "64", "--tile-pixels", "65536"]
            process = subprocess.Popen(args, stderr=subprocess.PIPE, text=True)
            # Loading the shared libraries alone can take 0.5 s on a busy
            # machine, and the pipeline compile (LLVM, under validation) that
            # follows cannot be interrupted: wait until the CLI catches SIGINT,
            # then long enough for tiles to be in flight.
            deadline = time.monotonic() + 30
            while not catches_sigint(process.pid) and time.monotonic() < deadline:
                time.sleep(0.01)
            time.sleep(SETTLE_SECONDS)
            self.assertIsNone(process.poll(), "the render finished before it could be interrupted")
            sent = time.monotonic()
            process.send_signal(signal.SIGINT)
            try:
                _, stderr = process.communicate(timeout=10)
            except subprocess.TimeoutExpired:
                process.kill()
                raise
            latency = time.monotonic() - sent
            self.assertEqual(process.returncode, 130, stderr)
            self.assertIn("error: interrupted; no image written", stderr)
            print(f"stopped {latency:.3f} s after SIGINT", file=sys.stderr)
            self.assertLess(latency, 1.0, f"took {latency:.2f} s to stop")
            self.assertEqual(os.listdir(out), [], "an output or temporary file was left behind")


if __name__ == "__main__":
    RAYTRACE, SCENES, REPO_SCENES, name = sys.argv[1:5]
    case = {"big_image": BigImageInTiles, "reproducible": Reproducible, "memory_preflight": MemoryPreflight,
            "no_vulkan_driver": NoVulkanDriver, "interrupt": Interrupt}[name]
    result = unittest.TextTestRunner(verbosity=2).run(unittest.defaultTestLoader.loadTestsFromTestCase(case))
    sys.exit(0 if result.wasSuccessful() else 1)
