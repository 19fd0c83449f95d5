"""Runs the real `raytrace` binary on every bad input and checks what a user
sees: the exit code, one `error: <file>: <where>: <what>` line on stderr, and
that no image appears and an existing image is left byte-identical.

Usage: test_cli_errors.py RAYTRACE {corpus BAD_DIR | cases CASES_JSON GOOD_SCENE | help}
"""

import json
import os
import subprocess
import sys
import tempfile
import unittest

RAYTRACE = None
ARGS = []
EXISTING_IMAGE = b"an image that must survive a failed render\n"


def run_raytrace(args, stdin=""):
    return subprocess.run([RAYTRACE, *args], input=stdin, capture_output=True, text=True, timeout=60)


class FailedRender:
    """A scratch directory to render into, and what it held before."""

    def __init__(self, test, output_name):
        self.test = test
        self.scratch = tempfile.TemporaryDirectory()
        self.dir = self.scratch.name
        self.output = os.path.join(self.dir, output_name)
        with open(os.path.join(self.dir, "regular_file"), "wb"):
            pass
        with open(os.path.join(self.dir, "existing.png"), "wb") as f:
            f.write(EXISTING_IMAGE)
        self.before = sorted(os.listdir(self.dir))

    def check_untouched(self):
        # No new file of any name: neither the image nor a leftover temporary.
        self.test.assertEqual(sorted(os.listdir(self.dir)), self.before)
        with open(os.path.join(self.dir, "existing.png"), "rb") as f:
            self.test.assertEqual(f.read(), EXISTING_IMAGE, "existing output file was modified")

    def close(self):
        self.scratch.cleanup()


def error_line(test, done, expected_exit):
    test.assertEqual(done.returncode, expected_exit, f"stderr: {done.stderr}")
    lines = done.stderr.splitlines()
    test.assertEqual(len(lines), 1, f"expected exactly one error line, got: {done.stderr!r}")
    test.assertTrue(lines[0].startswith("error: "), lines[0])
    test.assertEqual(done.stdout, "")
    return lines[0]


class BadSceneCorpus(unittest.TestCase):
    def test_every_bad_scene(self):
        bad_dir = ARGS[0]
        names = sorted(n[:-5] for n in os.listdir(bad_dir) if n.endswith(".json"))
        self.assertGreater(len(names), 100, "the bad-scene corpus went missing")
        print(f"{len(names)} bad scenes", file=sys.stderr)
        for name in names:
            scene = os.path.join(bad_dir, name + ".json")
            with open(os.path.join(bad_dir, name + ".expect"), encoding="utf-8") as f:
                fragment = f.readline().rstrip("\n")
            for output_name in ("out.exr", "existing.png"):
                with self.subTest(scene=name, output=output_name):
                    render = FailedRender(self, output_name)
                    try:
                        line = error_line(self, run_raytrace(["render", scene, "-o", render.output]), 2)
                        self.assertTrue(line.startswith(f"error: {scene}: "), line)
                        self.assertIn(fragment, line)
                        render.check_untouched()
                    finally:
                        render.close()


class CommandLineMistakes(unittest.TestCase):
    def test_every_case(self):
        with open(ARGS[0], encoding="utf-8") as f:
            cases = json.load(f)["cases"]
        good = ARGS[1]
        for case in cases:
            for output_name in ("out.png", "existing.png"):
                with self.subTest(case=case["name"], output=output_name):
                    render = FailedRender(self, output_name)
                    try:
                        def fill(text):
                            return (text.replace("{out}", render.output).replace("{tmp}", render.dir)
                                    .replace("{good}", good))
                        done = run_raytrace([fill(a) for a in case["args"]], case.get("stdin", ""))
                        line = error_line(self, done, case.get("exit", 2))
                        self.assertIn(fill(case["stderr"]), line)
                        render.check_untouched()
                    finally:
                        render.close()


class HelpAndVersion(unittest.TestCase):
    def test_help_exits_zero(self):
        for args in (["--help"], ["render", "--help"], ["-h"]):
            with self.subTest(args=args):
                done = run_raytrace(args)
                self.assertEqual(done.returncode, 0, done.stderr)
                self.assertIn("Usage:", done.stdout)

    def test_version_exits_zero(self):
        done = run_raytrace(["--version"])
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertRegex(done.stdout, r"^raytrace \d+\.\d+\.\d+")


if __name__ == "__main__":
    RAYTRACE, suite, ARGS = sys.argv[1], sys.argv[2], sys.argv[3:]
    selected = {"corpus": BadSceneCorpus, "cases": CommandLineMistakes, "help": HelpAndVersion}[suite]
    result = unittest.TextTestRunner(verbosity=2).run(unittest.defaultTestLoader.loadTestsFromTestCase(selected))
    sys.exit(0 if result.wasSuccessful() else 1)
