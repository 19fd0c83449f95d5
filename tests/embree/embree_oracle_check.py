"""The renderer against the Embree 3 reference (tools/bench/embree_ref): the
same scene file, read by the same parser, traced by Embree's triangles and by
spheres and cylinders written again as user geometry, on the CPU in both of
its modes (single rays, 4 x 4 packets).

Images: the two 8-bit images of a seed scene may differ by more than two
levels in at most 0.5 % of pixels. Two correct float renderers disagree by a
level through rounding (sRGB quantization of values a few ulps apart); more
only where a ray grazes a silhouette or an edge and the two intersection
tests decide differently, and whatever that ray's subtree sees then differs
(a glass sphere's rim in whitted1980). When this test was written, at 240x135
on lavapipe, 9 of the 11 seed scenes agreed to one level everywhere, showcase
had 1 pixel over two levels and whitted1980 11 (0.034 %).

Ray counts: on the opaque seed scenes every count (primary, shadow,
reflection, refraction) must be equal: the kernel and the reference apply the
same rules (a feeler per light above the horizon, a mirror child while
max_depth allows), so only a hit decided differently could change a count,
and on these scenes none is that close. whitted1980's glass sends refracted
rays through many surfaces, where that can happen: its total may differ by
1 in 10 000 (it differed by one shadow ray of 106 473).
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(REPO, "tests", "tools"))
from png_read import read_png_rgb8  # noqa: E402

RAYTRACE = os.environ.get("RT_RAYTRACE_BINARY", os.path.join(REPO, "build", "raytrace"))
EMBREE_REF = os.environ.get("RT_EMBREE_REF_BINARY", os.path.join(REPO, "build", "embree_ref"))
WIDTH, HEIGHT = 240, 135
LEVELS = 2              # a pixel "differs" when a channel is more than this many 8-bit levels off
MAX_DIFFERING = 0.005   # share of pixels that may differ
EXACT_COUNT_SCENES = ["reflections", "cylinder", "mesh_knot", "showcase", "triangles_b", "still_life_mtl"]
GLASS_SCENE, GLASS_RELATIVE_COUNT = "whitted1980", 1e-4
RAY_KINDS = ("primary", "shadow", "reflection", "refraction")


class EmbreeReferenceAgrees(unittest.TestCase):
    def setUp(self):
        self.workdir = tempfile.mkdtemp(prefix="raytrace-vs-embree-")
        self.addCleanup(shutil.rmtree, self.workdir)

    def run_ok(self, argv):
        done = subprocess.run(argv, capture_output=True, text=True)
        self.assertEqual(done.returncode, 0, f"{' '.join(argv)}: {done.stderr[-2000:]}")
        return done.stdout

    def ours(self, name):
        """(8-bit rows, {kind: count}) of `raytrace render`."""
        png, stats = (os.path.join(self.workdir, name + ext) for ext in (".ours.png", ".json"))
        self.run_ok([RAYTRACE, "render", os.path.join(REPO, "scenes", name + ".json"), "-o", png, "--width",
                     str(WIDTH), "--height", str(HEIGHT), "-q", "--stats-json", stats])
        with open(stats, encoding="utf-8") as f:
            return read_png_rgb8(png)[2], json.load(f)["rays"]

    def embree(self, name, mode):
        png = os.path.join(self.workdir, f"{name}.{mode}.png")
        out = self.run_ok([EMBREE_REF, os.path.join(REPO, "scenes", name + ".json"), "-o", png, "--mode", mode,
                           "--width", str(WIDTH), "--height", str(HEIGHT)])
        return read_png_rgb8(png)[2], json.loads(out)

    def compare(self, name):
        """Checks both modes' images against ours; returns [(ours, embree counts)] per mode."""
        ours_image, ours_rays = self.ours(name)
        counts = []
        for mode in ("single", "packet16"):
            image, report = self.embree(name, mode)
            self.assertEqual(report["rays"], sum(report[k] for k in RAY_KINDS))
            off = [(i, j, ours_image[j][i], image[j][i]) for j in range(HEIGHT) for i in range(WIDTH)
                   if max(abs(a - b) for a, b in zip(ours_image[j][i], image[j][i])) > LEVELS]
            print(f"{name} {mode}: {len(off)} of {WIDTH * HEIGHT} pixels differ by more than {LEVELS} levels; "
                  f"rays ours {ours_rays['total']}, Embree {report['rays']}", file=sys.stderr)
            self.assertLessEqual(len(off), MAX_DIFFERING * WIDTH * HEIGHT, f"first differing: {off[:5]}")
            counts.append((ours_rays, report))
        return counts

    def test_opaque_scenes_same_images_and_ray_counts(self):
        for name in EXACT_COUNT_SCENES:
            with self.subTest(scene=name):
                for ours, theirs in self.compare(name):
                    self.assertEqual({k: ours[k] for k in RAY_KINDS}, {k: theirs[k] for k in RAY_KINDS})

    def test_glass_scene_same_image_and_ray_count_within_rounding(self):
        for ours, theirs in self.compare(GLASS_SCENE):
            self.assertGreater(ours["refraction"], 0, "the glass scene traces refracted rays")
            self.assertEqual(ours["primary"], theirs["primary"])
            self.assertLessEqual(abs(ours["total"] - theirs["rays"]), GLASS_RELATIVE_COUNT * ours["total"])


if __name__ == "__main__":
    unittest.main()
