"""Runs the real `raytrace` binary on every bad input and checks what a user
sees: the exit code, one `error: <file>: <where>: <what>` line on stderr, and
that no image appears and an existing image is left byte-identical.

Usage: test_cli_errors.py RAYTRACE {corpus BAD_DIR | cases CASES_JSON GOOD_SCENE | endless GOOD_SCENE | help}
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


def run_raytrace(args, stdin="", env=None):
    return subprocess.run([RAYTRACE, *args], input=stdin, capture_output=True, text=True, timeout=60,
                          env=dict(os.environ, **(env or {})))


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
                        done = run_raytrace([fill(a) for a in case["args"]], case.get("stdin", ""), case.get("env"))
                        line = error_line(self, done, case.get("exit", 2))
                        self.assertIn(fill(case["stderr"]), line)
                        render.check_untouched()
                    finally:
                        render.close()


class EndlessInputs(unittest.TestCase):
    """Inputs that never end (issue 12): refused before reading, or stopped at
    the first NUL byte or at $RAYTRACE_MAX_INPUT_BYTES; running out of memory
    is exit 1 with a message. Without those checks each case here hangs until
    its timeout or aborts."""

    TIMEOUT = 60

    def render(self, args, stdin=None, env=None, preexec_fn=None, expected_exit=2):
        """Runs `raytrace ARGS -o existing.png`; args(d) makes its inputs in the scratch directory d."""
        render = FailedRender(self, "existing.png")
        inputs = tempfile.TemporaryDirectory()
        try:
            done = subprocess.run([RAYTRACE, *args(inputs.name), "-o", render.output], stdin=stdin,
                                  capture_output=True, text=True, timeout=self.TIMEOUT,
                                  env=dict(os.environ, **(env or {})), preexec_fn=preexec_fn)
            line = error_line(self, done, expected_exit)
            render.check_untouched()
            return line, inputs.name
        finally:
            render.close()
            inputs.cleanup()

    def endless_writer(self, chunk):
        """A process that writes `chunk` to its stdout until the reader goes away."""
        code = f"import sys\nc = bytes({list(chunk)!r}) * 65536\ntry:\n    while True: sys.stdout.buffer.write(c)\nexcept (BrokenPipeError, OSError):\n    pass"
        return subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL)

    def scene_with_mesh(self, directory, mesh_file):
        path = os.path.join(directory, "scene.json")
        with open(path, "w", encoding="utf-8") as f:
            json.dump({"camera": {"eye": [0, 0, -5], "look_at": [0, 0, 0]}, "materials": {"m": {}},
                       "objects": [{"type": "mesh", "file": mesh_file, "material": "m"}]}, f)
        return path

    def test_character_device_scene(self):
        line, _ = self.render(lambda d: ["render", "/dev/zero"])
        self.assertEqual(line, "error: /dev/zero: is a character device; expected a scene file (.json)")

    def test_character_device_mesh(self):
        # Allowed to read /dev, else it is refused sooner, as outside the scene's folder.
        line, _ = self.render(lambda d: ["render", self.scene_with_mesh(d, "/dev/zero"), "--allow-read", "/dev"])
        self.assertIn(": objects[0].file: /dev/zero: is a character device; expected an .obj file", line)

    def test_directory_mesh(self):
        def args(d):
            os.mkdir(os.path.join(d, "mesh.obj"))
            return ["render", self.scene_with_mesh(d, "mesh.obj")]
        line, _ = self.render(args)
        self.assertIn(": objects[0].file: mesh.obj: is a directory; expected an .obj file", line)

    def test_endless_zeros_on_standard_input(self):
        zeros = subprocess.Popen(["cat", "/dev/zero"], stdout=subprocess.PIPE)
        try:
            line, _ = self.render(lambda d: ["render", "-"], stdin=zeros.stdout)
        finally:
            zeros.kill()
            zeros.wait()
        self.assertEqual(line, "error: <stdin>: 1:1: NUL byte; scene files must be UTF-8 JSON text")

    def test_endless_zeros_from_a_fifo(self):
        for name, scene in (("scene", lambda fifo, d: fifo), ("mesh", self.scene_with_mesh)):
            with self.subTest(fifo_holds=name):
                writer = None

                def args(d):
                    nonlocal writer
                    fifo = os.path.join(d, "zeros")
                    os.mkfifo(fifo)
                    writer = subprocess.Popen(f"cat /dev/zero > {fifo}", shell=True, stderr=subprocess.DEVNULL)
                    return ["render", scene(fifo, d) if name == "scene" else self.scene_with_mesh(d, fifo)]
                try:
                    line, _ = self.render(args)
                finally:
                    writer.kill()
                    writer.wait()
                self.assertIn("NUL byte", line)

    def test_size_limit_from_the_environment(self):
        limit = {"RAYTRACE_MAX_INPUT_BYTES": "100"}
        line, _ = self.render(lambda d: ["render", ARGS[0]], env=limit)
        self.assertRegex(line, r"^error: .*: is \d+ bytes, larger than the input limit of 100 bytes "
                               r"\(set \$RAYTRACE_MAX_INPUT_BYTES to change it\)$")
        spaces = self.endless_writer(b" ")
        try:
            line, _ = self.render(lambda d: ["render", "-"], stdin=spaces.stdout, env=limit)
        finally:
            spaces.kill()
            spaces.wait()
        self.assertEqual(line, "error: <stdin>: is larger than the input limit of 100 bytes "
                               "(set $RAYTRACE_MAX_INPUT_BYTES to change it)")
        line, _ = self.render(lambda d: ["render", ARGS[0]], env={"RAYTRACE_MAX_INPUT_BYTES": "lots"})
        self.assertIn("$RAYTRACE_MAX_INPUT_BYTES is \"lots\"; expected a positive whole number of bytes", line)

    def test_out_of_memory_is_an_error_not_an_abort(self):
        import resource

        if os.environ.get("RT_SANITIZER_BUILD") == "1":
            # Not this build's behaviour to test: ASan reserves terabytes of
            # shadow address space (no RLIMIT_AS cap leaves room for it) and its
            # operator new aborts on out-of-memory instead of throwing bad_alloc.
            self.skipTest("SKIPPED under AddressSanitizer: out of memory aborts by design; tested in the regular build")

        # An endless string: the text buffer grows until the address-space cap refuses it.
        def cap():
            resource.setrlimit(resource.RLIMIT_AS, (1536 << 20, 1536 << 20))
        stream = subprocess.Popen([sys.executable, "-c", "import sys\nsys.stdout.buffer.write(b'{\"a\": \"')\n"
                                   "c = b'a' * (1 << 20)\ntry:\n    while True: sys.stdout.buffer.write(c)\n"
                                   "except (BrokenPipeError, OSError):\n    pass"],
                                  stdout=subprocess.PIPE, stderr=subprocess.DEVNULL)
        try:
            line, _ = self.render(lambda d: ["render", "-"], stdin=stream.stdout, preexec_fn=cap, expected_exit=1)
        finally:
            stream.kill()
            stream.wait()
        self.assertEqual(line, "error: out of memory")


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
    selected = {"corpus": BadSceneCorpus, "cases": CommandLineMistakes, "endless": EndlessInputs,
                "help": HelpAndVersion}[suite]
    result = unittest.TextTestRunner(verbosity=2).run(unittest.defaultTestLoader.loadTestsFromTestCase(selected))
    sys.exit(0 if result.wasSuccessful() else 1)
