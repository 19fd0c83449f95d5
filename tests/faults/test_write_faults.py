"""Writing the rendered files, through the real CLI: a write that fails part
way (EFBIG under RLIMIT_FSIZE, ENOSPC on a small tmpfs) ends in exit 1 with
`error: PATH: <strerror text>`, leaves every existing file byte-identical and
no temporary behind, for every output format, the AOV sidecars and the
--stats-json file (written in one set with the images); a run that fails
validation writes nothing; a missing or broken image writer module is an error that
names it; --version, validate and info load neither OpenImageIO nor a Vulkan
driver, and a PNG render does not load OpenImageIO.

Usage: test_write_faults.py RAYTRACE REPO_SCENE_DIR TEST_NAME
"""

import os
import resource
import shutil
import signal
import subprocess
import sys
import tempfile
import unittest

RAYTRACE = REPO_SCENES = None
FORMATS = ["png", "jpg", "tif", "ppm", "exr", "hdr"]
OLD = b"the previous contents, which must survive\n"


def scene():
    return os.path.join(REPO_SCENES, "showcase.json")


def render(args, file_limit=None, binary=None, cwd=None):
    def limit():
        # Ignored, SIGXFSZ no longer kills the process: write() fails with EFBIG.
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (file_limit, file_limit))

    # Tiles of 16 pixels keep every device buffer (256 bytes of pixels; the
    # showcase's scene arrays are smaller) below the limits these tests set,
    # which the image files pass: a driver that keeps device memory in files
    # (lavapipe of Mesa 25) needs each buffer to fit RLIMIT_FSIZE too, and
    # refuses the render otherwise (test_limit_below_device_memory).
    return subprocess.run([binary or RAYTRACE, "render", scene(), "--quiet", "--tile-pixels", "16", *args],
                          capture_output=True, text=True,
                          timeout=300, cwd=cwd, preexec_fn=limit if file_limit is not None else None)


def memory_in_a_file():
    """Whether the device keeps its memory in a file, as `raytrace devices` says."""
    listing = subprocess.run([RAYTRACE, "devices"], capture_output=True, text=True, timeout=60, check=True).stdout
    return "memory:  in a file" in listing


def plant(path):
    with open(path, "wb") as f:
        f.write(OLD)


def sizes_of(args, names):
    """The byte size of each named output of a render with `args` that works."""
    with tempfile.TemporaryDirectory() as out:
        done = render(args, cwd=out)
        if done.returncode != 0:
            raise AssertionError(done.stderr)
        return {n: os.path.getsize(os.path.join(out, n)) for n in names}


class WriteFailures(unittest.TestCase):
    def assertFailedCleanly(self, done, out, shown, reason, planted, exact=True):
        self.assertEqual(done.returncode, 1, done.stderr)
        self.assertIn(f"error: {shown}: {reason}\n" if exact else f"error: {shown} {reason}", done.stderr)
        for name in planted:
            with open(os.path.join(out, name), "rb") as f:
                self.assertEqual(f.read(), OLD, f"{name} was changed")
        self.assertEqual(sorted(os.listdir(out)), sorted(planted), "a temporary or partial file was left behind")

    def test_every_format_reports_file_too_large(self):
        for ext in FORMATS:
            with self.subTest(format=ext), tempfile.TemporaryDirectory() as out:
                name = "y." + ext
                plant(os.path.join(out, name))
                # 1920x1080 encodes to more than 192 KiB in every format (the
                # least, JPEG at quality 100: 275 KiB), and its device memory
                # (tiles of one 30 KiB row: 136 KiB on Mesa 25) fits.
                done = render(["-o", name, "--width", "1920", "--height", "1080", "--quality", "100"],
                              file_limit=192 << 10, cwd=out)
                self.assertFailedCleanly(done, out, name, "File too large", [name])

    def test_sidecars_all_or_none(self):
        args = ["-o", "y.png", "--width", "1920", "--height", "1080", "--aov", "normal"]
        planted = ["y.png", "y.normal.exr"]
        size = sizes_of(args, planted)
        # Room for the 8-bit colour file, not for the sidecar's three float
        # channels, written after it.
        limit = size["y.png"] + 1
        self.assertLess(limit, size["y.normal.exr"])
        with tempfile.TemporaryDirectory() as out:
            for name in planted:
                plant(os.path.join(out, name))
            done = render(args, file_limit=limit, cwd=out)
            self.assertFailedCleanly(done, out, "y.normal.exr", "File too large", planted)

    def test_stats_file_is_written_with_the_images_all_or_none(self):
        # A 16x16 PPM (783 bytes) is smaller than the stats and larger than any device buffer.
        args = ["-o", "y.ppm", "--width", "16", "--height", "16", "--stats-json", "stats.json"]
        size = sizes_of(args, ["y.ppm", "stats.json"])
        self.assertLess(size["y.ppm"], size["stats.json"])
        with tempfile.TemporaryDirectory() as out:
            planted = ["y.ppm", "stats.json"]
            for name in planted:
                plant(os.path.join(out, name))
            # Room for the image, not for the statistics: a run that fails
            # leaves neither new.
            done = render(args, file_limit=size["y.ppm"] + 1, cwd=out)
            if memory_in_a_file():
                # No limit passes the device memory and not an image smaller
                # than the stats: refused before rendering, nothing written
                # (CI runs this test on Mesa 22.3 as well, see .ci/run).
                self.assertFailedCleanly(done, out, "the file-size limit (ulimit -f) is",
                                         f"{size['y.ppm'] + 1} bytes", planted, exact=False)
                return
            self.assertFailedCleanly(done, out, "stats.json", "File too large", planted)

    def test_limit_below_device_memory(self):
        # A 1 KiB file-size limit: the device memory of any render passes it.
        # lavapipe of Mesa 25 keeps device memory in a memfd file, whose
        # ftruncate then fails; the driver maps the memory anyway and the
        # render died of SIGBUS. It must be a
        # clear error before anything is allocated; on a driver that mallocs
        # device memory (Mesa 22.3) the render runs and the image write fails.
        with tempfile.TemporaryDirectory() as out:
            plant(os.path.join(out, "y.png"))
            done = subprocess.run([RAYTRACE, "render", scene(), "--quiet", "-o", "y.png", "--width", "160",
                                   "--height", "90"], capture_output=True, text=True, timeout=300, cwd=out,
                                  preexec_fn=lambda: (signal.signal(signal.SIGXFSZ, signal.SIG_IGN),
                                                      resource.setrlimit(resource.RLIMIT_FSIZE, (1024, 1024))))
            if memory_in_a_file():
                self.assertEqual(done.returncode, 1, done.stderr)
                self.assertRegex(done.stderr, r"error: the file-size limit \(ulimit -f\) is 1024 bytes, but the "
                                 r"render needs \d+ bytes of device memory, which its driver \(llvmpipe")
                self.assertEqual(sorted(os.listdir(out)), ["y.png"])
                with open(os.path.join(out, "y.png"), "rb") as f:
                    self.assertEqual(f.read(), OLD)
            else:
                self.assertFailedCleanly(done, out, "y.png", "File too large", ["y.png"])

    def test_full_disk_reports_no_space(self):
        with tempfile.TemporaryDirectory() as mnt:
            mounted = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=16k", "tmpfs", mnt],
                                     capture_output=True, text=True)
            if mounted.returncode != 0:
                print(f"SKIPPED: ENOSPC case, cannot mount a tmpfs: {mounted.stderr.strip()}", file=sys.stderr)
                self.skipTest("cannot mount a tmpfs: " + mounted.stderr.strip())
            try:
                for ext in FORMATS:
                    with self.subTest(format=ext):
                        target = os.path.join(mnt, "y." + ext)
                        plant(target)
                        # 640x360 is far more than 16 KiB in every format.
                        done = render(["-o", target, "--width", "640", "--height", "360"])
                        self.assertFailedCleanly(done, mnt, target, "No space left on device", ["y." + ext])
                        os.remove(target)
            finally:
                subprocess.run(["umount", mnt], check=True)


class ImageModule(unittest.TestCase):
    def copy_binary(self, out):
        binary = os.path.join(out, "bin", "raytrace")
        os.mkdir(os.path.dirname(binary))
        shutil.copy(RAYTRACE, binary)
        return binary

    def test_missing_module_is_named(self):
        with tempfile.TemporaryDirectory() as out:
            binary = self.copy_binary(out)
            plant(os.path.join(out, "y.jpg"))
            done = render(["-o", "y.jpg", "--width", "16", "--height", "16"], binary=binary, cwd=out)
            self.assertEqual(done.returncode, 1, done.stderr)
            self.assertIn(f"error: {out}/bin/raytrace-image.so: image writer module not found", done.stderr)
            self.assertIn(f"{out}/lib/raytrace/raytrace-image.so", done.stderr)
            self.assertEqual(sorted(os.listdir(out)), ["bin", "y.jpg"])
            # PNG needs no module (libpng in the binary); AOV sidecars (EXR) do.
            done = render(["-o", "y.png", "--width", "16", "--height", "16"], binary=binary, cwd=out)
            self.assertEqual(done.returncode, 0, done.stderr)
            done = render(["-o", "z.png", "--width", "16", "--height", "16", "--aov", "depth"], binary=binary,
                          cwd=out)
            self.assertEqual(done.returncode, 1, done.stderr)
            self.assertIn("image writer module not found", done.stderr)
            self.assertEqual(sorted(os.listdir(out)), ["bin", "y.jpg", "y.png"])

    def test_broken_module_is_named(self):
        with tempfile.TemporaryDirectory() as out:
            binary = self.copy_binary(out)
            module = os.path.join(out, "bin", "raytrace-image.so")
            with open(module, "wb") as f:
                f.write(b"not an ELF file")
            plant(os.path.join(out, "y.exr"))
            done = render(["-o", "y.exr", "--width", "16", "--height", "16"], binary=binary, cwd=out)
            self.assertEqual(done.returncode, 1, done.stderr)
            self.assertIn(f"error: {module}: cannot load the image writer module: ", done.stderr)
            with open(os.path.join(out, "y.exr"), "rb") as f:
                self.assertEqual(f.read(), OLD)

    def loaded_libraries(self, args, cwd=None):
        done = subprocess.run([RAYTRACE, *args], capture_output=True, text=True, timeout=300, cwd=cwd,
                              env=dict(os.environ, LD_DEBUG="libs"))
        self.assertEqual(done.returncode, 0, done.stderr)
        loaded = [l for l in done.stderr.splitlines() if "calling init:" in l]
        self.assertTrue(loaded, "LD_DEBUG=libs printed nothing: cannot check")
        return "\n".join(loaded)

    def test_commands_that_write_no_image_load_neither_oiio_nor_a_driver(self):
        for args in (["--version"], ["validate", scene()], ["info", scene()]):
            with self.subTest(command=args[0]):
                loaded = self.loaded_libraries(args)
                self.assertNotIn("OpenImageIO", loaded)
                self.assertNotIn("raytrace-image", loaded)
                self.assertNotIn("lvp", loaded)  # lavapipe's ICD, libvulkan_lvp.so

    def test_png_needs_no_oiio_and_other_formats_load_it(self):
        with tempfile.TemporaryDirectory() as out:
            small = ["render", scene(), "--width", "16", "--height", "16", "--quiet", "-o"]
            self.assertNotIn("OpenImageIO", self.loaded_libraries([*small, "y.png"], cwd=out))
            loaded = self.loaded_libraries([*small, "y.jpg"], cwd=out)
            self.assertIn("raytrace-image.so", loaded)
            self.assertIn("OpenImageIO", loaded)


class FailedRuns(unittest.TestCase):
    """A run that exits non-zero leaves no new output: a Vulkan validation
    message (here the best-practices checks' performance warnings, which any
    render on lavapipe triggers) fails the run before any file is written."""

    def test_validation_failure_writes_nothing(self):
        env = dict(os.environ, RAYTRACE_VALIDATION="1",
                   VK_LAYER_ENABLES="VK_VALIDATION_FEATURE_ENABLE_BEST_PRACTICES_EXT")
        args = ["-o", "y.png", "--width", "16", "--height", "16", "--aov", "depth", "--stats-json", "stats.json"]
        for planted in ([], ["y.png", "y.depth.exr", "stats.json"]):
            with self.subTest(planted=planted), tempfile.TemporaryDirectory() as out:
                for name in planted:
                    plant(os.path.join(out, name))
                done = subprocess.run([RAYTRACE, "render", scene(), *args], capture_output=True, text=True,
                                      timeout=300, cwd=out, env=env)
                self.assertEqual(done.returncode, 1, done.stderr)
                self.assertRegex(done.stderr, r"error: Vulkan validation reported [0-9]+ message\(s\)\n$")
                self.assertNotIn("rendered ", done.stderr, "the summary claims a file was written")
                self.assertEqual(sorted(os.listdir(out)), sorted(planted), "a file was written or left behind")
                for name in planted:
                    with open(os.path.join(out, name), "rb") as f:
                        self.assertEqual(f.read(), OLD, f"{name} was changed")


if __name__ == "__main__":
    RAYTRACE, REPO_SCENES, name = sys.argv[1:4]
    case = {"write_failures": WriteFailures, "image_module": ImageModule, "failed_runs": FailedRuns}[name]
    result = unittest.TextTestRunner(verbosity=2).run(unittest.defaultTestLoader.loadTestsFromTestCase(case))
    sys.exit(0 if result.wasSuccessful() else 1)
