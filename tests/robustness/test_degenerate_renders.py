"""Renders scenes built to provoke NaN/Inf (degenerate primitives, rays exactly
parallel to surfaces or axes, a camera inside a sphere, lights on surfaces,
1e6 and 1e-6 coordinates) with the real CLI under each intersection-method
family, and checks every float pixel is finite and the CLI warns exactly once
per degenerate object.

Usage: test_degenerate_renders.py RAYTRACE SCENE_DIR EXPECTED_WARNINGS_JSON
"""

import json
import os
import subprocess
import sys
import tempfile
import unittest

import exr_probe

METHOD_FAMILIES = {
    "default": [],
    "naive": ["--triangle", "cramer", "--sphere", "naive", "--cylinder", "basic", "--offset", "fixed"],
    "float64": ["--precision", "float64"],
}


class DegenerateScenes(unittest.TestCase):
    def test_every_scene_renders_finite_pixels(self):
        raytrace, scene_dir, warnings_file = sys.argv[1:4]
        with open(warnings_file, encoding="utf-8") as f:
            expected_warnings = json.load(f)
        names = sorted(n[:-5] for n in os.listdir(scene_dir) if n.endswith(".json"))
        self.assertGreaterEqual(len(names), 10)
        with tempfile.TemporaryDirectory() as out_dir:
            for name in names:
                scene = os.path.join(scene_dir, name + ".json")
                for family, flags in METHOD_FAMILIES.items():
                    with self.subTest(scene=name, methods=family):
                        image = os.path.join(out_dir, f"{name}.{family}.exr")
                        done = subprocess.run([raytrace, "render", scene, "-o", image, *flags],
                                              capture_output=True, text=True, timeout=120)
                        self.assertEqual(done.returncode, 0, done.stderr)
                        warnings = [l for l in done.stderr.splitlines() if l.startswith("warning: ")]
                        expected = [f"warning: {scene}: {w}" for w in expected_warnings.get(name, [])]
                        self.assertEqual(len(warnings), len(expected), done.stderr)
                        for line, prefix in zip(sorted(warnings), sorted(expected)):
                            self.assertTrue(line.startswith(prefix), f"{line!r} does not start with {prefix!r}")
                        facts = exr_probe.stats(image)
                        self.assertEqual(facts["nan"], [0, 0, 0], f"NaN pixels in {image}")
                        self.assertEqual(facts["inf"], [0, 0, 0], f"Inf pixels in {image}")


if __name__ == "__main__":
    result = unittest.TextTestRunner(verbosity=2).run(
        unittest.defaultTestLoader.loadTestsFromTestCase(DegenerateScenes))
    sys.exit(0 if result.wasSuccessful() else 1)
