"""$SOURCE_DATE_EPOCH (reproducible-builds.org): the same render twice gives the same bytes.

With the variable set, every format that carries metadata (PNG through
libpng, EXR, TIFF and JPEG through OpenImageIO) must be byte-identical between two
runs, its DateTime must be the epoch formatted in UTC (read back by oiiotool
and, for PNG, from the tIME chunk by hand; the expected text comes from
Python's datetime), and its description must hold no render time. A
malformed value is refused before rendering: exit 2, one error line, no file.
"""
import datetime
import os
import re
import shutil
import struct
import subprocess
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
RAYTRACE = os.environ.get("RT_RAYTRACE_BINARY", os.path.join(REPO, "build", "raytrace"))
SCENE = os.path.join(REPO, "scenes", "shadow.json")
FORMATS = (".png", ".exr", ".tif", ".jpg")


def exif_date_time(epoch):
    return datetime.datetime.fromtimestamp(epoch, datetime.timezone.utc).strftime("%Y:%m:%d %H:%M:%S")


def png_time_chunk(path):
    """(year, month, day, hour, minute, second) of a PNG's tIME chunk, or None (PNG spec section 11.3.6.1)."""
    with open(path, "rb") as f:
        data = f.read()
    offset = 8  # the signature
    while offset < len(data):
        length, kind = struct.unpack(">I4s", data[offset:offset + 8])
        if kind == b"tIME":
            return struct.unpack(">HBBBBB", data[offset + 8:offset + 8 + length])
        offset += 12 + length
    return None


class SourceDateEpoch(unittest.TestCase):
    def setUp(self):
        self.workdir = tempfile.mkdtemp(prefix="raytrace-source-date-")
        self.addCleanup(shutil.rmtree, self.workdir)

    def render(self, output, epoch, *extra):
        env = dict(os.environ)
        env.pop("SOURCE_DATE_EPOCH", None)
        if epoch is not None:
            env["SOURCE_DATE_EPOCH"] = epoch
        return subprocess.run([RAYTRACE, "render", SCENE, "-o", output, "--width", "48", "--height", "27", "-q",
                               *extra], env=env, capture_output=True, text=True)

    def metadata(self, path):
        info = subprocess.run(["oiiotool", "--info", "-v", path], capture_output=True, text=True, check=True).stdout
        return dict(re.findall(r'^\s*(DateTime|ImageDescription): "(.*)"$', info, re.MULTILINE))

    def test_two_renders_are_byte_identical_and_dated_by_the_epoch(self):
        epoch = "951782400"  # 2000-02-29 00:00:00 UTC
        for ext in FORMATS:
            with self.subTest(format=ext):
                first, second = (os.path.join(self.workdir, name + ext) for name in ("first", "second"))
                for path in (first, second):
                    done = self.render(path, epoch)
                    self.assertEqual(done.returncode, 0, done.stderr)
                with open(first, "rb") as a, open(second, "rb") as b:
                    self.assertTrue(a.read() == b.read(), f"{ext} differs between two runs")
                meta = self.metadata(first)
                self.assertEqual(meta.get("DateTime"), exif_date_time(int(epoch)))
                self.assertIn("raytrace render of", meta.get("ImageDescription", ""))
                self.assertIsNone(re.search(r"\d s\b", meta["ImageDescription"]), meta["ImageDescription"])

    def test_the_first_and_last_seconds_in_the_png_time_chunk(self):
        for epoch in ("0", "253402300799"):  # 1970-01-01 00:00:00 and 9999-12-31 23:59:59
            with self.subTest(epoch=epoch):
                path = os.path.join(self.workdir, "edge.png")
                done = self.render(path, epoch)
                self.assertEqual(done.returncode, 0, done.stderr)
                stamp = datetime.datetime.fromtimestamp(int(epoch), datetime.timezone.utc)
                self.assertEqual(png_time_chunk(path),
                                 (stamp.year, stamp.month, stamp.day, stamp.hour, stamp.minute, stamp.second))
                self.assertEqual(self.metadata(path).get("DateTime"), exif_date_time(int(epoch)))

    def test_aov_sidecars_are_reproducible_too(self):
        paths = [os.path.join(self.workdir, name + ".png") for name in ("first", "second")]  # AOVs beside, as EXR
        for path in paths:
            done = self.render(path, "1700000000", "--aov", "depth,normal")
            self.assertEqual(done.returncode, 0, done.stderr)
        sidecars = sorted(p for p in os.listdir(self.workdir) if p.startswith("first") and p != "first.png")
        self.assertTrue(sidecars, "no AOV sidecar written")
        for name in sidecars:
            with open(os.path.join(self.workdir, name), "rb") as a, \
                    open(os.path.join(self.workdir, name.replace("first", "second", 1)), "rb") as b:
                self.assertTrue(a.read() == b.read(), f"{name} differs between two runs")

    def test_without_the_variable_the_date_is_now_and_the_time_is_described(self):
        path = os.path.join(self.workdir, "now.png")
        before = datetime.datetime.now(datetime.timezone.utc).replace(microsecond=0)
        done = self.render(path, None)
        after = datetime.datetime.now(datetime.timezone.utc)
        self.assertEqual(done.returncode, 0, done.stderr)
        meta = self.metadata(path)
        stamped = datetime.datetime.strptime(meta["DateTime"], "%Y:%m:%d %H:%M:%S")
        stamped = stamped.replace(tzinfo=datetime.timezone.utc)
        self.assertTrue(before <= stamped <= after, f"{stamped} not within [{before}, {after}]")
        self.assertRegex(meta["ImageDescription"], r", \d+\.\d{3} s on ")

    def test_malformed_values_are_refused_before_rendering(self):
        for value in ("", "soon", "-1", "1.5", " 1", "1e9", "253402300800", "99999999999999999999999"):
            with self.subTest(value=value):
                path = os.path.join(self.workdir, "refused.png")
                done = self.render(path, value)
                self.assertEqual(done.returncode, 2, done.stderr)
                self.assertEqual(done.stderr.count("\n"), 1, done.stderr)
                self.assertIn(f'error: $SOURCE_DATE_EPOCH is "{value}"', done.stderr)
                self.assertEqual(os.listdir(self.workdir), [], "a refused render left a file")


if __name__ == "__main__":
    unittest.main()
