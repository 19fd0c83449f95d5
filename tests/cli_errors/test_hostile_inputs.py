"""The real `raytrace` binary against what a hostile probe tried (issue 21):
limits and signals that used to kill it, outputs that clash with each other or
with inputs, files outside the folders a scene may read, and standard output
that cannot be written. Each case checks the exit code, the one error line and
that nothing was lost or left behind.

Usage: test_hostile_inputs.py RAYTRACE GOOD_SCENE MESH_SCENE SUITE
"""

import json
import os
import resource
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
import unittest

RAYTRACE = GOOD = MESH_SCENE = None
OLD = b"an image that must survive\n"


def run(args, timeout=120, **kwargs):
    return subprocess.run([RAYTRACE, *args], capture_output=True, text=True, timeout=timeout, **kwargs)


class Scratch(unittest.TestCase):
    """A fresh directory with a copy of the good scene and an old image."""

    def setUp(self):
        self.tmp = tempfile.mkdtemp()
        self.scene = os.path.join(self.tmp, "scene.json")
        shutil.copy(GOOD, self.scene)
        self.old = os.path.join(self.tmp, "old.png")
        with open(self.old, "wb") as f:
            f.write(OLD)

    def tearDown(self):
        shutil.rmtree(self.tmp)

    def path(self, *parts):
        return os.path.join(self.tmp, *parts)

    def listing(self):
        return sorted(os.listdir(self.tmp))

    def assert_error(self, done, code, fragment):
        self.assertEqual(done.returncode, code, done.stderr)
        lines = done.stderr.splitlines()
        self.assertEqual(len(lines), 1, done.stderr)
        self.assertTrue(lines[0].startswith("error: "), lines[0])
        self.assertIn(fragment, lines[0])
        return lines[0]

    def assert_old_intact(self):
        with open(self.old, "rb") as f:
            self.assertEqual(f.read(), OLD)


class OutputClashes(Scratch):
    """Two outputs, or an output and an input, that are one file: exit 2 before rendering."""

    def refused(self, args, fragment):
        before = self.listing()
        line = self.assert_error(run(args), 2, fragment)
        self.assertEqual(self.listing(), before)
        self.assert_old_intact()
        return line

    def test_stats_json_onto_the_image(self):
        # 31cd6c6 replaced the image with the statistics, exit 0.
        self.refused(["render", self.scene, "-o", self.old, "--stats-json", self.old],
                     f"--stats-json {self.old} is the same file as --output {self.old}")

    def test_the_same_file_by_another_name(self):
        os.symlink("old.png", self.path("link.png"))
        self.refused(["render", self.scene, "-o", self.old, "--stats-json", self.path("link.png")],
                     "is the same file as --output")
        self.refused(["render", self.scene, "-o", self.path("new.png"), "--stats-json", self.path(".", "new.png")],
                     "is the same file as --output")

    def test_stats_json_onto_an_aov_sidecar(self):
        self.refused(["render", self.scene, "-o", self.path("new.png"), "--aov", "depth",
                      "--stats-json", self.path("new.depth.exr")],
                     "is the same file as AOV file " + self.path("new.depth.exr"))

    def test_an_output_onto_the_scene_or_a_mesh(self):
        scene_png = self.path("x.png")
        shutil.copy(GOOD, scene_png)
        self.refused(["render", scene_png, "-o", scene_png], f"--output {scene_png} is the scene file")
        with open(self.path("mesh.png"), "w") as f:
            f.write("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
        meshed = self.path("meshed.json")
        with open(meshed, "w") as f:
            json.dump({"camera": {"eye": [0, 0, -5], "look_at": [0, 0, 0]}, "materials": {"m": {}},
                       "objects": [{"type": "mesh", "file": "mesh.png", "material": "m"}]}, f)
        self.refused(["render", meshed, "-o", self.path("mesh.png")],
                     f"is the mesh file {meshed}: objects[0].file: mesh.png; an output must not replace an input")

    def test_stats_json_that_cannot_be_written(self):
        # 31cd6c6 rendered first and failed afterwards.
        self.refused(["render", self.scene, "-o", self.path("new.png"), "--stats-json", self.path("no", "s.json")],
                     "directory " + self.path("no") + " does not exist")
        os.mkdir(self.path("dir.json"))
        self.refused(["render", self.scene, "-o", self.path("new.png"), "--stats-json", self.path("dir.json")],
                     "is a directory")


class Limits(Scratch):
    def test_file_size_limit_is_an_error_not_a_signal(self):
        # 31cd6c6 died of SIGXFSZ (exit 153) and left .old.png.tmpPID.png behind.
        # 192 KiB: below the 1080p showcase's PNG (370 KiB), above its device
        # memory with tiles of one row (136 KiB), which lavapipe of Mesa 25
        # keeps in a file the limit bounds too (tests/faults/test_write_faults.py).
        # --quiet: a slow run (a sanitizer build) would print progress lines too.
        def cap():
            resource.setrlimit(resource.RLIMIT_FSIZE, (192 << 10, 192 << 10))
        before = self.listing()
        done = run(["render", os.path.join(os.path.dirname(MESH_SCENE), "showcase.json"), "-o", self.old, "--width", "1920",
                    "--height", "1080", "--tile-pixels", "16", "--quiet"], preexec_fn=cap,
                   env=dict(os.environ, MESA_SHADER_CACHE_DISABLE="true"))
        self.assert_error(done, 1, f"error: {self.old}: File too large")
        self.assertEqual(self.listing(), before)
        self.assert_old_intact()

    def test_long_output_names_that_the_system_allows_render(self):
        # 255 bytes is a legal name; 31cd6c6's temporary, .NAME.tmpPID.EXT, was not.
        name = "a" * 251 + ".png"
        done = run(["render", self.scene, "-o", self.path(name), "--quiet"])
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertEqual(sorted(set(self.listing()) - {"scene.json", "old.png"}), [name])
        too_long = "a" * 252 + ".png"
        self.assert_error(run(["render", self.scene, "-o", self.path(too_long)]), 2,
                          "file name of 256 bytes is longer than the 255 its folder allows")

    def test_integers_on_the_command_line_are_decimal(self):
        # 31cd6c6 read --width 010 as octal: an image 8 pixels wide.
        out = self.path("ten.png")
        done = run(["render", self.scene, "-o", out, "--width", "010", "--height", "007", "--quiet"])
        self.assertEqual(done.returncode, 0, done.stderr)
        with open(out, "rb") as f:
            header = f.read(24)
        self.assertEqual(header[12:16], b"IHDR")
        self.assertEqual((int.from_bytes(header[16:20], "big"), int.from_bytes(header[20:24], "big")), (10, 7))

    def test_environment_variables_are_validated(self):
        for name, value, fragment in [
            ("RAYTRACE_MEMORY_LIMIT_MB", "abc", "$RAYTRACE_MEMORY_LIMIT_MB is \"abc\"; expected"),
            ("RAYTRACE_MEMORY_LIMIT_MB", "-5", "$RAYTRACE_MEMORY_LIMIT_MB is \"-5\"; expected"),
            ("RAYTRACE_MEMORY_LIMIT_MB", "", "$RAYTRACE_MEMORY_LIMIT_MB is \"\"; expected"),
            ("RAYTRACE_VALIDATION", "yes", "$RAYTRACE_VALIDATION is \"yes\"; expected 0 or 1"),
            ("RAYTRACE_ALLOW_READ", self.path("missing"), "$RAYTRACE_ALLOW_READ: " + self.path("missing")),
        ]:
            with self.subTest(name=name, value=value):
                done = run(["render", self.scene, "-o", self.path("new.png")], env=dict(os.environ, **{name: value}))
                self.assert_error(done, 2, fragment)
                self.assertNotIn("new.png", self.listing())


class StandardOutput(Scratch):
    def test_stats_to_a_full_or_closed_standard_output(self):
        # 31cd6c6 exited 0 with the statistics lost.
        with open("/dev/full", "w") as full:
            done = subprocess.run([RAYTRACE, "render", self.scene, "-o", self.path("new.png"), "--stats", "--quiet"],
                                  stdout=full, stderr=subprocess.PIPE, text=True, timeout=120)
        self.assertEqual(done.returncode, 1, done.stderr)
        self.assertIn("error: cannot write to standard output: No space left on device", done.stderr)
        done = subprocess.run([RAYTRACE, "render", self.scene, "-o", self.path("new2.png"), "--stats", "--quiet"],
                              stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, timeout=120,
                              preexec_fn=lambda: os.close(1))
        self.assertEqual(done.returncode, 1, done.stderr)
        self.assertIn("error: cannot write to standard output: Bad file descriptor", done.stderr)

    def test_validate_and_info_to_a_full_standard_output(self):
        for command in ("validate", "info"):
            with self.subTest(command=command), open("/dev/full", "w") as full:
                done = subprocess.run([RAYTRACE, command, self.scene], stdout=full, stderr=subprocess.PIPE, text=True,
                                      timeout=120)
                self.assertEqual(done.returncode, 1, done.stderr)
                self.assertIn("error: cannot write to standard output: No space left on device", done.stderr)


def pending_signals(pid):
    """The process-wide pending signal mask from /proc (ShdPnd), 0 when none waits."""
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith("ShdPnd:"):
                return int(line.split()[1], 16)
    return 0


class Signals(Scratch):
    def test_a_second_interrupt_says_so(self):
        # Blocked reading a FIFO scene (the handlers are in place by then), the
        # process gets two SIGINTs: the second ends it at once, and 31cd6c6 said nothing.
        fifo = self.path("scene.fifo")
        os.mkfifo(fifo)
        process = subprocess.Popen([RAYTRACE, "render", fifo, "-o", self.path("new.png")],
                                   stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        opened, finished = threading.Event(), threading.Event()

        def writer():
            with open(fifo, "w"):  # returns once the renderer opened its end
                opened.set()
                finished.wait(60)
        thread = threading.Thread(target=writer)
        thread.start()
        try:
            self.assertTrue(opened.wait(60))
            process.send_signal(signal.SIGINT)
            # Two signals still pending at once would merge into one: the second goes once the first is taken.
            deadline = time.monotonic() + 60
            while pending_signals(process.pid) and time.monotonic() < deadline:
                time.sleep(0.01)
            process.send_signal(signal.SIGINT)
            _, stderr = process.communicate(timeout=60)
        finally:
            finished.set()
            thread.join()
        self.assertEqual(process.returncode, 130, stderr)
        self.assertEqual(stderr, "error: interrupted again; stopped at once, no partial file left\n")
        self.assertNotIn("new.png", self.listing())


class ReadRestriction(Scratch):
    """A scene reads under its own folder; --allow-read and $RAYTRACE_ALLOW_READ widen it."""

    def setUp(self):
        super().setUp()
        os.mkdir(self.path("scene"))
        os.mkdir(self.path("models"))
        with open(self.path("models", "tri.obj"), "w") as f:
            f.write("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
        self.meshed = self.path("scene", "meshed.json")
        with open(self.meshed, "w") as f:
            json.dump({"camera": {"eye": [0, 0, -5], "look_at": [0, 0, 0]}, "materials": {"m": {}},
                       "objects": [{"type": "mesh", "file": "../models/tri.obj", "material": "m"}]}, f)

    def test_every_command_refuses_a_mesh_outside(self):
        for args in (["validate", self.meshed], ["info", self.meshed],
                     ["render", self.meshed, "-o", self.path("new.png")]):
            with self.subTest(command=args[0]):
                line = self.assert_error(run(args), 2, "objects[0].file: ../models/tri.obj: resolves to ")
                self.assertIn("outside the folders this scene may read", line)
                self.assertIn("--allow-read DIR", line)
        self.assertNotIn("new.png", self.listing())

    def test_the_option_and_the_variable_widen_it(self):
        done = run(["validate", "--allow-read", self.path("models"), self.meshed])
        self.assertEqual(done.returncode, 0, done.stderr)
        done = run(["validate", self.meshed], env=dict(os.environ, RAYTRACE_ALLOW_READ="/nonexistent-x:" + self.tmp))
        self.assert_error(done, 2, "$RAYTRACE_ALLOW_READ: /nonexistent-x is not a directory")
        done = run(["validate", self.meshed], env=dict(os.environ, RAYTRACE_ALLOW_READ=self.tmp))
        self.assertEqual(done.returncode, 0, done.stderr)
        done = run(["render", self.meshed, "-o", self.path("new.png"), "--allow-read", self.path("missing")])
        self.assert_error(done, 2, "--allow-read " + self.path("missing") + ": ")

    def test_a_scene_on_standard_input_reads_under_the_working_directory(self):
        with open(self.meshed) as f:
            text = f.read()
        done = run(["validate", "-"], input=text, cwd=self.path("scene"))
        self.assert_error(done, 2, "outside the folders this scene may read")
        done = run(["validate", "-"], input=text.replace("../models/", "models/"), cwd=self.tmp)
        self.assertEqual(done.returncode, 0, done.stderr)


class DriverUnderAddressSpaceLimit(Scratch):
    def test_mesh_knot_under_ulimit_v_never_crashes(self):
        # 31cd6c6 died of SIGSEGV inside lavapipe in some of these runs; each
        # must now render (exit 0) or say it ran out of memory (exit 1).
        if os.environ.get("RT_SANITIZER_BUILD") == "1":
            self.skipTest("SKIPPED under AddressSanitizer: its shadow memory needs more address space than the cap")
        outcomes = {}
        for run_index in range(12):
            for cap_kb in (400000, 700000, 1200000):
                def cap(limit=cap_kb << 10):
                    resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
                out = self.path(f"knot{run_index}.exr")
                done = subprocess.run([RAYTRACE, "render", MESH_SCENE, "-o", out, "--width", "64", "--height", "36",
                                       "--quiet"], capture_output=True, text=True, timeout=120, preexec_fn=cap)
                outcomes.setdefault(done.returncode, []).append(cap_kb)
                with self.subTest(run=run_index, cap_kb=cap_kb):
                    self.assertIn(done.returncode, (0, 1), done.stderr)
                    if done.returncode == 1:
                        self.assertRegex(done.stderr, r"^error: out of memory")
        print(f"outcomes by exit code: { {code: len(caps) for code, caps in outcomes.items()} }", file=sys.stderr)


if __name__ == "__main__":
    RAYTRACE, GOOD, MESH_SCENE, suite = [os.path.abspath(a) for a in sys.argv[1:4]] + [sys.argv[4]]
    selected = {"clashes": OutputClashes, "limits": Limits, "stdout": StandardOutput, "signals": Signals,
                "read": ReadRestriction, "ulimit": DriverUnderAddressSpaceLimit}[suite]
    result = unittest.TextTestRunner(verbosity=2).run(unittest.defaultTestLoader.loadTestsFromTestCase(selected))
    sys.exit(0 if result.wasSuccessful() else 1)
