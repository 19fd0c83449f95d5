"""The renderer against POV-Ray 3.7, an independent implementation of the same
shading model (scene2pov maps the scene; tests/tools/test_scene2pov.py proves
that mapping against a Python model of the equations). Every seed scene
(scenes/*.json, the mesh scene included), at a small size: the two 8-bit
images must agree to one level almost everywhere. A pixel may differ more only
where a ray grazes an edge or silhouette and the two renderers' float
arithmetic decides differently, or on a smooth mesh where the geometric normal
faces away from a light that the interpolated normal faces (our kernel leaves
that light out, POV-Ray lights the point): at most 0.05 % of pixels (the open
cylinder seen from inside once was 0.18 %: this catches it). On mesh_knot, when
the mesh export was written, 5 pixels differed by more than one level, two of
them (by 16 and 18) of that second kind; a flat export differed in 2785.
A scene with transparent materials (whitted1980's glass) is compared with
their transparency set to 0 on both sides: POV-Ray's transmit is a different
model (scene2pov refuses it); refraction is checked against geometry in
tests/render/whitted_test.cpp and tests/stability/refraction_test.cpp.
"""
import glob
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
sys.path[:0] = [HERE, os.path.join(REPO, "tools")]
import scene2pov  # noqa: E402
from png_read import read_png_rgb8  # noqa: E402

RAYTRACE = os.environ.get("RT_RAYTRACE_BINARY", os.path.join(REPO, "build", "raytrace"))
SEED_SCENES = sorted(os.path.splitext(os.path.basename(path))[0]
                     for path in glob.glob(os.path.join(REPO, "scenes", "*.json")))
WIDTH, HEIGHT = 240, 135


class RendererAgreesWithPovRay(unittest.TestCase):
    def setUp(self):
        self.workdir = tempfile.mkdtemp(prefix="raytrace-vs-povray-")
        self.addCleanup(shutil.rmtree, self.workdir)

    def opaque_scene(self, name):
        """The seed scene, or a copy in the work directory with every material opaque."""
        scene_path = os.path.join(REPO, "scenes", name + ".json")
        with open(scene_path, encoding="utf-8") as f:
            scene = json.load(f)
        materials = scene.get("materials", {}).values()
        if not any(m.get("transparency", 0) > 0 for m in materials):
            return scene_path
        for m in materials:
            m.pop("transparency", None)
            m.pop("ior", None)
        for obj in scene.get("objects", []):  # mesh files stay where the seed scene says
            if obj.get("type") == "mesh" and not os.path.isabs(obj["file"]):
                obj["file"] = os.path.join(REPO, "scenes", obj["file"])
        path = os.path.join(self.workdir, name + ".opaque.json")
        with open(path, "w", encoding="utf-8") as f:
            json.dump(scene, f)
        return path

    def render_both(self, name):
        scene_path = self.opaque_scene(name)
        ours = os.path.join(self.workdir, name + ".ours.png")
        done = subprocess.run([RAYTRACE, "render", scene_path, "-o", ours, "--width", str(WIDTH),
                               "--height", str(HEIGHT), "-q"], capture_output=True, text=True)
        self.assertEqual(done.returncode, 0, done.stderr)
        pov = os.path.join(self.workdir, name + ".pov")
        theirs = os.path.join(self.workdir, name + ".povray.png")
        scene2pov.export_scene_file(scene_path, pov, width=WIDTH, height=HEIGHT)
        done = subprocess.run(scene2pov.povray_command(pov, theirs, WIDTH, HEIGHT, threads=2),
                              capture_output=True, text=True)
        self.assertEqual(done.returncode, 0, done.stderr[-2000:])
        return read_png_rgb8(ours)[2], read_png_rgb8(theirs)[2]

    def test_seed_scenes(self):
        self.assertIn("mesh_knot", SEED_SCENES)
        for name in SEED_SCENES:
            with self.subTest(scene=name):
                ours, theirs = self.render_both(name)
                off = [(i, j, ours[j][i], theirs[j][i]) for j in range(HEIGHT) for i in range(WIDTH)
                       if max(abs(a - b) for a, b in zip(ours[j][i], theirs[j][i])) > 1]
                print(f"{name}: {len(off)} of {WIDTH * HEIGHT} pixels differ by more than one level", file=sys.stderr)
                self.assertLessEqual(len(off), 0.0005 * WIDTH * HEIGHT,
                                     f"{len(off)} pixels differ by more than one level; first: {off[:5]}")


if __name__ == "__main__":
    unittest.main()
