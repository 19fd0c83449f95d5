"""Faults and limits, through the real CLI: a tiled image larger than one
storage buffer, AOV tiles within the device's buffer range, a scene array
beyond it, bit-identical output across runs, thread counts and tile splits,
the memory preflight, a missing Vulkan driver, Ctrl-C and the other stop
signals, and the finished rows they keep for --continue.

Usage: test_faults.py RAYTRACE SCENE_DIR REPO_SCENE_DIR TEST_NAME
"""

import json
import math
import os
import re
import resource
import signal
import subprocess
import sys
import tempfile
import time
import unittest

import exr_probe
from render_process import catches, rendering, wait_until_rendering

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


def vulkaninfo_storage_ranges():
    """(deviceName, maxStorageBufferRange) of each device, in the loader's order (as `raytrace devices`)."""
    text = subprocess.run(["vulkaninfo"], capture_output=True, text=True, timeout=120).stdout
    names = re.findall(r"deviceName\s*=\s*(.*)", text)
    ranges = [int(v) for v in re.findall(r"maxStorageBufferRange\s*=\s*(\d+)", text)]
    return list(zip(names, ranges))


class AovTilesWithinRange(unittest.TestCase):
    def test_largest_tile_budget_with_aovs_is_validation_clean(self):
        # 4096 px rows of AOVs are 128 KiB; the whole 2304-row image would be
        # 288 MiB in one AOV buffer, beyond lavapipe's 128 MiB range.
        with tempfile.TemporaryDirectory() as out:
            image, stats = os.path.join(out, "aov.exr"), os.path.join(out, "stats.json")
            done = render([os.path.join(SCENES, "one_sphere_big.json"), "-o", image, "--tile-pixels", str(1 << 28),
                           "--aov", "depth", "--stats-json", stats], env={"RAYTRACE_VALIDATION": "1"})
            # Any validation message (VUID-VkWriteDescriptorSet-descriptorType-00333) makes this exit 1.
            self.assertEqual(done.returncode, 0, done.stderr)
            self.assertNotIn("Validation", done.stderr)
            with open(stats, encoding="utf-8") as f:
                facts = json.load(f)
            rows = facts["tile_rows"]
            self.assertEqual(facts["tiles"], math.ceil(2304 / rows))
            range_bytes = dict(vulkaninfo_storage_ranges())[facts["device"]]
            self.assertLessEqual(rows * 4096 * 16 * 2, range_bytes, "the AOV tile (2 vec4 per pixel) exceeds the range")
            # Depth of the sphere's nearest point: the eye is 5 from the centre, radius 1.
            self.assertAlmostEqual(exr_probe.pixel(image, 2048, 1152)[3], 4.0, delta=1e-3)


class SceneArrayBeyondRange(unittest.TestCase):
    """The scene arrays are texel buffers (host_device.h), bounded by
    maxTexelBufferElements (lavapipe: 128 M texels, 2 GiB), not by the storage
    range: a triangle array past the 128 MiB storage range renders, validation
    clean. The refusal beyond a device's limits is proven on fake limits in
    BufferPlan.ASceneArrayBeyondTheRangeIsRefusedNamingArraySizeAndLimit."""

    def test_triangles_beyond_the_storage_range_render_validation_clean(self):
        ranges = [r for _, r in vulkaninfo_storage_ranges()]
        self.assertTrue(ranges, "vulkaninfo lists no device")
        device = min(range(len(ranges)), key=lambda i: ranges[i])
        limit = ranges[device]
        self.assertLessEqual(limit, 1 << 29, "no device with a storage range small enough to exceed here")
        triangles = limit // 64 + 1  # 64 B per packed triangle: one more than a storage buffer holds
        with tempfile.TemporaryDirectory() as out:
            # A strip of quads: 2 triangles per pair of vertices.
            quads = (triangles + 1) // 2
            with open(os.path.join(out, "strip.obj"), "w", encoding="ascii") as f:
                f.write("".join(f"v {i} 0 0\nv {i} 1 0\n" for i in range(quads + 1)))
                f.write("".join(f"f {2*i+1} {2*i+3} {2*i+2}\nf {2*i+2} {2*i+3} {2*i+4}\n" for i in range(quads)))
            scene = os.path.join(out, "strip.json")
            with open(scene, "w", encoding="ascii") as f:
                # The strip runs along +x from the origin; the camera looks at its start.
                json.dump({"version": 1,
                           "camera": {"eye": [2, 0.5, -5], "look_at": [2, 0.5, 0], "up": [0, 1, 0], "fov_y_deg": 30},
                           "render": {"width": 8, "height": 8, "background": [0, 0, 0]},
                           "lights": [{"type": "point", "position": [2, 0.5, -5], "intensity": [1, 1, 1]}],
                           "materials": {"m": {"kd": [1, 1, 1]}},
                           "objects": [{"type": "mesh", "file": "strip.obj", "material": "m"}]}, f)
            image, stats = os.path.join(out, "x.exr"), os.path.join(out, "stats.json")
            done = render([scene, "-o", image, "--device", str(device), "--stats-json", stats],
                          env={"RAYTRACE_VALIDATION": "1"})
            self.assertEqual(done.returncode, 0, done.stderr)
            with open(stats, encoding="utf-8") as f:
                facts = json.load(f)
            self.assertGreater(facts["buffer_bytes"]["scene"], limit)
            # The centre pixel sees the strip, lit head-on: kd * n.l = 1 (no ambient term lights it further).
            self.assertGreater(exr_probe.pixel(image, 4, 4)[0], 0.5)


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


def start_render(args, signum=signal.SIGINT):
    """Starts a render and returns once its handler for `signum` is installed."""
    process = subprocess.Popen([RAYTRACE, "render", *args], stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 30
    while not catches(process.pid, signum) and time.monotonic() < deadline:
        time.sleep(0.01)
    return process


def finish(process, timeout):
    try:
        _, stderr = process.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        process.kill()
        raise
    return stderr


# A render long enough to be interrupted mid-way: the 100 k-triangle knot
# through its BVH at 4096x4096 and 64 bounces, many seconds on lavapipe (the
# showcase there now renders in about 3 s, too close to the settle time).
def long_scene():
    return os.path.join(REPO_SCENES, "mesh_knot.json")


LONG = ["--width", "4096", "--height", "4096", "--max-depth", "64"]


class Interrupt(unittest.TestCase):
    def test_sigint_stops_within_a_second_and_keeps_only_its_finished_rows(self):
        with tempfile.TemporaryDirectory() as out:
            image = os.path.join(out, "long.exr")
            # 16K-pixel tiles keep the two in-flight tiles the process must
            # wait for well under a second on a 2-core lavapipe at load 7 (64K
            # tiles stopped in 0.9-2.1 s there, the default 512K ones in
            # 0.5-0.7 s on an idle machine: too little margin).
            args = [RAYTRACE, "render", long_scene(), "-o", image, *LONG, "--tile-pixels", "16384"]
            process = subprocess.Popen(args, stderr=subprocess.PIPE, text=True)
            # Interrupted while tiles are in flight, not while loading.
            wait_until_rendering(process)
            self.assertIsNone(process.poll(), "the render finished before it could be interrupted")
            sent = time.monotonic()
            process.send_signal(signal.SIGINT)
            # The render stops when its tiles in flight are done: then it
            # exits, or first writes the rows it finished (the kept file's
            # temporary appears), which takes as long as their bytes take.
            stopped = None
            while stopped is None and time.monotonic() - sent < 10:
                if process.poll() is not None or os.listdir(out):
                    stopped = time.monotonic()
                time.sleep(0.002)
            try:
                _, stderr = process.communicate(timeout=60)
            except subprocess.TimeoutExpired:
                process.kill()
                raise
            latency = (stopped or time.monotonic()) - sent
            self.assertEqual(process.returncode, 130, stderr)
            kept = os.path.join(out, ".long.exr.partial")
            self.assertRegex(stderr, "error: interrupted; no image written; [0-9]+ of 4096 rows kept in " +
                             re.escape(kept) + "\n")
            print(f"stopped {latency:.3f} s after SIGINT", file=sys.stderr)
            # The promise is the release build's: within a second. A sanitizer
            # build's exit adds its own work after the stop: LeakSanitizer's
            # scan of the driver's mappings took 1.7 s with lavapipe of Mesa 25
            # (3.3 s to exit in all, against 0.27 s for the release build).
            bound = 8.0 if os.environ.get("RT_SANITIZER_BUILD") == "1" else 1.0
            self.assertLess(latency, bound, f"took {latency:.2f} s to stop")
            self.assertEqual(os.listdir(out), [".long.exr.partial"], "an output or temporary file was left behind")


class StopSignals(unittest.TestCase):
    def test_each_signal_exits_128_plus_its_number_and_keeps_only_finished_rows(self):
        scene = long_scene()
        for signum, code in ((signal.SIGHUP, 129), (signal.SIGINT, 130), (signal.SIGTERM, 143)):
            self.assertEqual(code, 128 + signum)
            with self.subTest(signal=signum.name), tempfile.TemporaryDirectory() as out:
                process = start_render([scene, "-o", os.path.join(out, "x.exr"), *LONG, "--tile-pixels", "65536"],
                                       signum)
                self.assertIsNone(process.poll(), "the render finished before it could be stopped")
                process.send_signal(signum)
                stderr = finish(process, 60)
                self.assertEqual(process.returncode, code, stderr)
                self.assertIn("error: interrupted; no image written", stderr)
                # Stopped at once: rows already finished, if any, are kept, and nothing else.
                kept = "rows kept in " + os.path.join(out, ".x.exr.partial") in stderr
                self.assertEqual(os.listdir(out), [".x.exr.partial"] if kept else [])

    def test_second_signal_ends_a_long_tile_at_once(self):
        with tempfile.TemporaryDirectory() as out:
            # One tile of 16 M pixels: the first signal waits for it, for minutes.
            process = start_render([long_scene(), "-o", os.path.join(out, "x.exr"), *LONG, "--tile-pixels", str(1 << 28)])
            wait_until_rendering(process)
            process.send_signal(signal.SIGINT)
            time.sleep(1.0)
            self.assertIsNone(process.poll(), "the first signal must let the tile finish, not kill the process")
            sent = time.monotonic()
            process.send_signal(signal.SIGTERM)
            stderr = finish(process, 10)
            latency = time.monotonic() - sent
            # Exited (not killed by the signal: that would be -15) with 128 + SIGTERM.
            self.assertEqual(process.returncode, 143, stderr)
            self.assertLess(latency, 2.0, f"took {latency:.2f} s to stop")
            self.assertEqual(os.listdir(out), [])

    def test_second_signal_while_keeping_rows_removes_the_temporary_file(self):
        with tempfile.TemporaryDirectory() as out:
            # Some 800 finished rows of 4096 pixels: a kept file of ~50 MB, written and synced for a while.
            process = start_render([long_scene(), "-o", os.path.join(out, "x.exr"), *LONG, "--tile-pixels", "65536"])
            wait_until_rendering(process)
            time.sleep(3.0)
            process.send_signal(signal.SIGINT)
            deadline = time.monotonic() + 30
            while not os.listdir(out) and process.poll() is None and time.monotonic() < deadline:
                time.sleep(0.002)
            self.assertTrue(any(".tmp" in n for n in os.listdir(out)), "the kept rows' temporary did not appear")
            process.send_signal(signal.SIGTERM)
            stderr = finish(process, 10)
            self.assertEqual(process.returncode, 143, stderr)
            self.assertIn("error: interrupted again; stopped at once, no partial file left", stderr)
            self.assertEqual(os.listdir(out), [], "the temporary of the kept rows was left behind")

    def test_second_signal_while_writing_removes_the_temporary_file(self):
        with tempfile.TemporaryDirectory() as out:
            image = os.path.join(out, "big.exr")
            # 4096x2304 RGBA + depth float32: encoded in memory first, then written
            # to the temporary and synced, which takes a while for ~100 MB.
            process = start_render([os.path.join(SCENES, "one_sphere_big.json"), "-o", image, "--aov", "depth"])
            temporary = []
            deadline = time.monotonic() + 300
            while not temporary and process.poll() is None and time.monotonic() < deadline:
                temporary = [n for n in os.listdir(out) if n.startswith(".big.tmp")]
                time.sleep(0.005)
            self.assertTrue(temporary, "no temporary file appeared")
            # Both while the temporary is being written and synced (~0.15 s here):
            # the first lets the finished render be written, the second ends the
            # write. Two different signals: while the writer sits in fsync a
            # second SIGINT would merge with a first one still pending.
            process.send_signal(signal.SIGINT)
            time.sleep(0.01)
            process.send_signal(signal.SIGTERM)
            stderr = finish(process, 10)
            if process.returncode == 0:
                # The second signal came once the image was being renamed into
                # place (or was): the run finished, the image whole, nothing else left.
                self.assertIn("rendered 4096x2304", stderr)
                self.assertEqual(os.listdir(out), ["big.exr"], "a temporary file was left beside the image")
                whole = exr_probe.stats(image)
                self.assertEqual((whole["width"], whole["height"]), (4096, 2304))
                return
            # 128 + whichever signal was handled second: when both are pending
            # at once (the writer was in fsync) the kernel runs SIGTERM's handler first.
            self.assertIn(process.returncode, (130, 143), stderr)
            self.assertEqual(os.listdir(out), [], "the temporary file or a partial image was left behind")


def stop_after(args, pause, signum=signal.SIGINT, preexec_fn=None):
    """A render stopped by `signum` `pause` seconds after its tiles got under way (or
    it ended; a cold shader cache makes the time before them long); (exit code, stderr)."""
    process = subprocess.Popen([RAYTRACE, "render", *args], stderr=subprocess.PIPE, text=True,
                               preexec_fn=preexec_fn)
    deadline = time.monotonic() + 30
    while not catches(process.pid, signum) and time.monotonic() < deadline and process.poll() is None:
        time.sleep(0.01)
    rendering(process)
    time.sleep(pause)
    if process.poll() is None:
        process.send_signal(signum)
    return process.wait(timeout=300), process.stderr.read()


KEPT_ROWS = re.compile(r"error: interrupted; no image written; ([0-9]+) of ([0-9]+) rows kept in (.*)\n")
FIXED_DATE = {"SOURCE_DATE_EPOCH": "1700000000"}


def read_bytes(path):
    with open(path, "rb") as f:
        return f.read()


class Continue(unittest.TestCase):
    """--continue: the rows an interrupted render kept, and only the rest rendered."""

    def setUp(self):
        os.environ.update(FIXED_DATE)  # fixed metadata: two renders of one image write the same bytes

    def tearDown(self):
        del os.environ["SOURCE_DATE_EPOCH"]

    def interrupted_until_done(self, args, out):
        """Stops the render again and again, each run continuing the last, until one finishes
        after at least one stop kept rows; returns the kept rows after each stop that kept any."""
        kept_rows, pause = [], 1.0
        for attempt in range(12):
            signum = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)[attempt % 3]
            code, stderr = stop_after([*args, *(["--continue"] if attempt else [])], pause, signum)
            if code == 0 and not kept_rows:  # done before any stop kept rows: again, stopped sooner
                for name in os.listdir(out):
                    os.remove(os.path.join(out, name))
                pause /= 2
                continue
            if code == 0:
                return kept_rows
            self.assertEqual(code, 128 + signum, stderr)
            match = KEPT_ROWS.search(stderr)
            if match:
                rows = int(match.group(1))
                self.assertGreaterEqual(rows, kept_rows[-1] if kept_rows else 1, "kept rows were lost")
                kept_rows.append(rows)
                self.assertEqual(os.listdir(out), [os.path.basename(match.group(3))],
                                 "only the kept file may be left after a stop")
            else:
                self.assertIn("error: interrupted; no image written\n", stderr)
                pause += 0.5  # the first tiles may not be done yet on a loaded machine
        self.fail("the render never finished")

    def check_continued_equals_whole(self, name, args, outputs):
        with tempfile.TemporaryDirectory() as whole, tempfile.TemporaryDirectory() as out:
            done = render([*args, "-o", os.path.join(whole, name), "--quiet"])
            self.assertEqual(done.returncode, 0, done.stderr)
            kept_rows = self.interrupted_until_done([*args, "-o", os.path.join(out, name), "--quiet"], out)
            self.assertTrue(kept_rows, "no stop kept any rows: the test proved nothing")
            self.assertEqual(sorted(os.listdir(out)), sorted(outputs), "the kept file or a temporary was left")
            for output in outputs:
                self.assertEqual(read_bytes(os.path.join(out, output)), read_bytes(os.path.join(whole, output)),
                                 f"{output} of the continued render differs from the uninterrupted one")

    def test_continued_render_is_the_uninterrupted_renders_bytes(self):
        args = [long_scene(), "--width", "768", "--height", "768", "--max-depth", "64", "--tile-pixels", "16384",
                "--aov", "depth,normal"]
        self.check_continued_equals_whole("c.png", args, ["c.png", "c.depth.exr", "c.normal.exr"])

    def test_continued_adaptive_band_is_the_uninterrupted_bands_bytes(self):
        # A band of an adaptive render with AOVs: two passes, the second a
        # list of pixels; the rows kept are those both passes finished.
        args = [os.path.join(REPO_SCENES, "showcase.json"), "--width", "640", "--height", "360", "--samples", "6",
                "--aa-threshold", "0.0", "--aov", "albedo", "--tile", "1/2", "--tile-pixels", "4096"]
        self.check_continued_equals_whole("c.exr", args, ["c.exr"])

    def stopped_with_rows_done(self, args, out, preexec_fn=None):
        """stderr of a render stopped once some rows were done: sooner when one
        finished first (its files removed), later when one kept none."""
        pause = 1.0
        for _ in range(10):
            code, stderr = stop_after(args, pause, preexec_fn=preexec_fn)
            if code == 0:
                for name in os.listdir(out):
                    os.remove(os.path.join(out, name))
                pause /= 2
                continue
            self.assertEqual(code, 130, stderr)
            if "rows kept in" in stderr or "rows could not be kept" in stderr:
                return stderr
            pause += 0.5
        self.fail("no stop came after some rows were done")

    def kept_file(self, out, args):
        """An interrupted render's kept file in `out`."""
        self.stopped_with_rows_done([*args, "-o", os.path.join(out, "k.png")], out)
        return os.path.join(out, ".k.png.partial")

    def test_kept_tiles_of_another_render_are_refused(self):
        options = {"--width": "512", "--height": "512", "--max-depth": "64", "--tile-pixels": "8192"}

        def args(**changes):
            changed = dict(options, **{"--" + k.replace("_", "-"): v for k, v in changes.items()})
            return [long_scene(), "--quiet", *(word for pair in changed.items() for word in pair)]
        with tempfile.TemporaryDirectory() as out:
            kept = self.kept_file(out, args())
            before = read_bytes(kept)
            for change, message in (
                    ({"max_depth": "3"}, ": the kept tiles are of another scene or other options (fingerprint "),
                    ({"epsilon": "0.001"}, ": the kept tiles are of another scene or other options (fingerprint "),
                    ({"width": "256"}, ": the kept tiles are of a 512x512 image, this render is 256x512"),
                    ({"tile": "0/2"}, ": the kept tiles are of the window 0,0,512,512, this render's is 0,0,512,256"),
                    ({"aov": "depth"}, ": the kept tiles are of AOVs none, this render's are depth")):
                with self.subTest(change=change):
                    done = render([*args(**change), "-o", os.path.join(out, "k.png"), "--continue"])
                    self.assertEqual(done.returncode, 2, done.stderr)
                    self.assertIn("error: " + kept + message, done.stderr)
                    self.assertIn("; remove the file or render without --continue\n", done.stderr)
                    self.assertEqual(os.listdir(out), [".k.png.partial"])
                    self.assertEqual(read_bytes(kept), before)
            with open(kept, "wb") as f:
                f.write(before[:len(before) // 2])
            done = render([*args(), "-o", os.path.join(out, "k.png"), "--continue"])
            self.assertEqual(done.returncode, 2, done.stderr)
            self.assertIn(f"error: {kept}: not a whole kept-tiles file (pixels cut short); remove it to render "
                          "from the start\n", done.stderr)

    def test_continue_with_nothing_kept_renders_every_row(self):
        args = [os.path.join(REPO_SCENES, "showcase.json"), "--width", "96", "--height", "64"]
        with tempfile.TemporaryDirectory() as out:
            whole, continued = os.path.join(out, "whole.png"), os.path.join(out, "c.png")
            self.assertEqual(render([*args, "-o", whole, "--quiet"]).returncode, 0)
            done = render([*args, "-o", continued, "--continue"])
            self.assertEqual(done.returncode, 0, done.stderr)
            self.assertIn(f"note: no kept tiles in {os.path.join(out, '.c.png.partial')}; rendering every row\n",
                          done.stderr)
            self.assertEqual(read_bytes(continued), read_bytes(whole))

    def test_kept_rows_that_cannot_be_written_leave_nothing(self):
        def file_limit():
            signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
            resource.setrlimit(resource.RLIMIT_FSIZE, (1 << 20, 1 << 20))
        # The showcase's arrays and one-row tiles fit the 1 MiB limit (a driver
        # that keeps device memory in a file needs them to); its kept rows,
        # 64 KiB each, pass it at the 17th.
        args = [os.path.join(REPO_SCENES, "showcase.json"), "--width", "4096", "--height", "1024", "--samples", "2",
                "--tile-pixels", "4096"]
        with tempfile.TemporaryDirectory() as out:
            image = os.path.join(out, "f.png")
            for _ in range(5):
                stderr = self.stopped_with_rows_done([*args, "-o", image], out, preexec_fn=file_limit)
                if "rows could not be kept" in stderr:
                    break
                os.remove(os.path.join(out, ".f.png.partial"))  # too few rows to pass the limit: again
            else:
                self.fail("no stop kept rows past the limit")
            self.assertIn("error: interrupted; no image written, and the finished rows could not be kept: " +
                          os.path.join(out, ".f.png.partial") + ": File too large\n", stderr)
            self.assertEqual(os.listdir(out), [], "a partial kept file or temporary was left")


if __name__ == "__main__":
    RAYTRACE, SCENES, REPO_SCENES, name = sys.argv[1:5]
    case = {"big_image": BigImageInTiles, "reproducible": Reproducible, "memory_preflight": MemoryPreflight,
            "no_vulkan_driver": NoVulkanDriver, "interrupt": Interrupt, "stop_signals": StopSignals,
            "aov_tiles_within_range": AovTilesWithinRange, "scene_array_beyond_range": SceneArrayBeyondRange,
            "continue": Continue}[name]
    result = unittest.TextTestRunner(verbosity=2).run(unittest.defaultTestLoader.loadTestsFromTestCase(case))
    sys.exit(0 if result.wasSuccessful() else 1)
