"""tools/scene2pov.py: POV-Ray renders of exported scenes against our image model computed in Python.

Every expectation comes from tests/tools/reference_model.py (the model's
formulas: pinhole camera, ray/primitive intersection, Phong with shadow
feelers, mirror reflection, sRGB8) or from geometry worked out here, never
from the exporter's own output. Images are small so the suite runs in seconds.
Needs POV-Ray 3.7 (`povray`); skipped without it. Run:
  python3 -m unittest discover -s tests/tools     (or python3 -m pytest tests/tools)
"""

import copy
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
SCRIPT = os.path.join(REPO, "tools", "scene2pov.py")
sys.path[:0] = [HERE, os.path.join(REPO, "tools")]

import scene2pov  # noqa: E402
from png_read import read_png_rgb8  # noqa: E402
from reference_model import ReferenceScene, add, dot, mul, normalize, srgb8_colour, sub  # noqa: E402

POVRAY = shutil.which("povray")
W, H = 64, 48


def front_camera():
    return {"eye": [0, 0, -5], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov_y_deg": 40}


def scene(objects, materials, lights=(), camera=None, **render):
    settings = {"width": W, "height": H, "max_depth": 5}
    settings.update(render)
    return {"version": 1, "camera": camera or front_camera(), "render": settings,
            "lights": list(lights), "materials": materials, "objects": objects}


def quad(a, b, c, d, material):
    """Two triangles covering the planar quadrilateral a-b-c-d."""
    return [{"type": "triangle", "vertices": [a, b, c], "material": material},
            {"type": "triangle", "vertices": [a, c, d], "material": material}]


def level_difference(p, q):
    return max(abs(x - y) for x, y in zip(p, q))


@unittest.skipUnless(POVRAY, "POV-Ray (povray) is not installed")
class PovRayCase(unittest.TestCase):
    def setUp(self):
        self.workdir = tempfile.mkdtemp(prefix="scene2pov-test-")
        self.addCleanup(shutil.rmtree, self.workdir)

    def render(self, scene_json, max_depth=None):
        """Export with scene2pov and render with its own povray_command; returns rows of (r, g, b).

        Mesh files are read from the work directory.
        """
        pov_path = os.path.join(self.workdir, "scene.pov")
        png_path = os.path.join(self.workdir, "scene.png")
        width, height = scene_json["render"]["width"], scene_json["render"]["height"]
        with open(pov_path, "w") as f:
            f.write(scene2pov.scene_to_pov(scene_json, "test.json", max_depth=max_depth, scene_dir=self.workdir))
        result = subprocess.run(scene2pov.povray_command(pov_path, png_path, width, height, threads=2),
                                capture_output=True, text=True)
        self.assertEqual(result.returncode, 0, result.stderr[-2000:])
        got_width, got_height, rows = read_png_rgb8(png_path)
        self.assertEqual((got_width, got_height), (width, height))
        return rows

    def assert_matches_model(self, scene_json, tolerance, max_depth=None):
        """Every pixel within `tolerance` 8-bit levels of the reference model; returns (image, expected, model)."""
        image = self.render(scene_json, max_depth)
        model = ReferenceScene(scene_json, max_depth=max_depth)
        expected = model.render()
        bad = [(i, j, image[j][i], expected[j][i])
               for j in range(model.height) for i in range(model.width)
               if level_difference(image[j][i], expected[j][i]) > tolerance]
        self.assertEqual(bad[:8], [], f"{len(bad)} pixels off by more than {tolerance} levels "
                                      "(column, row, POV-Ray, model)")
        return image, expected, model


class AmbientAndBackground(PovRayCase):
    KA = [0.2, 0.05, 0.6]
    AMBIENT = [1.0, 0.5, 0.25]
    BACKGROUND = [1.7, 0.002, 0.3]  # > 1 clamps; 0.002 lies on the linear segment of sRGB

    def test_ambient_only_sphere_and_background_are_exact_srgb8(self):
        materials = {"flat": {"ka": self.KA, "kd": [0.5, 0.8, 0.25]}}
        image = self.render(scene([{"type": "sphere", "center": [0, 0, 0], "radius": 1.5, "material": "flat"}],
                                  materials, background=self.BACKGROUND, ambient=self.AMBIENT))
        # Constant colours, so no geometric tolerance is needed: encoding must be exact.
        self.assertEqual(image[H // 2][W // 2], srgb8_colour([a * b for a, b in zip(self.KA, self.AMBIENT)]))
        self.assertEqual(image[0][0], srgb8_colour(self.BACKGROUND))
        # By hand: 1.7 clamps to 255; 12.92*0.002*255 = 6.6; (1.055*0.3^(1/2.4) - 0.055)*255 = 148.9.
        self.assertEqual(image[0][0], (255, 7, 149))

    def test_channel_with_zero_kd_keeps_its_ambient_under_light(self):
        materials = {"m": {"ka": [0.1, 0.25, 0.05], "kd": [0.6, 0.0, 0.3]}}
        lights = [{"type": "point", "position": [3, 4, -5], "intensity": [1, 1, 1]}]
        image = self.assert_matches_model(
            scene([{"type": "sphere", "center": [0, 0, 0], "radius": 1.5, "material": "m"}], materials, lights), 1)[0]
        lit = image[H // 2 - 6][W // 2 - 6]  # light at +x: image left (right = -x)
        self.assertEqual(lit[1], srgb8_colour([0, 0.25, 0])[1])
        self.assertGreater(lit[0], srgb8_colour([0.1, 0, 0])[0] + 20, "red channel should be lit")


class CameraGeometry(PovRayCase):
    def skewed_camera(self):
        return {"eye": [2, 1.5, -4], "look_at": [-0.5, 0.3, 1], "up": [0.2, 1, 0.1], "fov_y_deg": 50}

    def test_projected_sphere_centres_land_inside_their_spheres(self):
        camera = self.skewed_camera()
        colours = [[0.9, 0.1, 0.1], [0.1, 0.9, 0.1], [0.1, 0.1, 0.9], [0.9, 0.9, 0.1]]
        centres = [[-1.5, 1.2, 1.0], [0.8, -0.6, 2.0], [-2.0, -1.0, 3.0], [0.2, 0.9, -1.0]]
        materials = {f"c{k}": {"ka": c, "kd": [0, 0, 0]} for k, c in enumerate(colours)}
        objects = [{"type": "sphere", "center": p, "radius": 0.2, "material": f"c{k}"}
                   for k, p in enumerate(centres)]
        image, _, model = self.assert_matches_model(scene(objects, materials, camera=camera), 0)
        for p, colour in zip(centres, colours):
            i, j = model.camera.pixel_of(p)
            self.assertTrue(0 <= i < W and 0 <= j < H, f"{p} projects outside the image")
            self.assertEqual(image[j][i], srgb8_colour(colour), f"sphere at {p}, pixel ({i}, {j})")

    def test_points_along_right_and_up_appear_right_and_up(self):
        camera = front_camera()
        basis = ReferenceScene(scene([], {}, camera=camera)).camera
        # Looking along +z with y up, right = cross(z, y) = -x in right-handed coordinates;
        # an export that mirrors one axis without compensating puts this sphere on the left.
        self.assertEqual(basis.right, [-1.0, 0.0, 0.0])
        ahead = add(basis.eye, mul(basis.forward, 5.0))
        materials = {"white": {"ka": [1, 1, 1], "kd": [0, 0, 0]}}
        for offset, half in ((mul(basis.right, 1.2), "right"), (mul(basis.up, 0.9), "top")):
            with self.subTest(half=half):
                sphere = {"type": "sphere", "center": add(ahead, offset), "radius": 0.3, "material": "white"}
                image = self.render(scene([sphere], materials, camera=camera))
                lit = [(i, j) for j in range(H) for i in range(W) if image[j][i] != (0, 0, 0)]
                self.assertGreater(len(lit), 10)
                if half == "right":
                    self.assertTrue(all(i >= W // 2 for i, _ in lit), "sphere along +right must be on the right")
                else:
                    self.assertTrue(all(j < H // 2 for _, j in lit), "sphere along +up must be in the top half")


class Lighting(PovRayCase):
    LIGHT = {"type": "point", "position": [-4, 5, -6], "intensity": [0.9, 0.8, 1.0]}

    def sphere_scene(self, material):
        return scene([{"type": "sphere", "center": [0, 0, 0], "radius": 1.6, "material": "m"}],
                     {"m": material}, [self.LIGHT], ambient=[0.5, 0.5, 0.5])

    def test_lambert_diffuse_within_one_level(self):
        material = {"ka": [0.1, 0.05, 0.08], "kd": [0.7, 0.5, 0.2]}
        image = self.assert_matches_model(self.sphere_scene(material), 1)[0]
        # A pixel on the light-facing side shows kd*I*(n.l) + ka*Ia well above the ambient level.
        i, j = W // 2 + 8, H // 2 - 8  # light at -x, up: image right (right = -x), top
        self.assertGreater(image[j][i][0], srgb8_colour([0.05, 0, 0])[0] + 40)

    def test_blinn_phong_specular_within_two_levels(self):
        for shininess in (10, 80):
            with self.subTest(shininess=shininess):
                material = {"ka": [0.05, 0.05, 0.05], "kd": [0.3, 0.2, 0.6], "ks": [0.7, 0.7, 0.7],
                            "shininess": shininess}
                _, expected, _ = self.assert_matches_model(self.sphere_scene(material), 2)
                without = ReferenceScene(self.sphere_scene(dict(material, ks=[0, 0, 0])))
                gain = max(sum(expected[j][i]) - sum(without.pixel(i, j)) for j in range(H) for i in range(W))
                self.assertGreater(gain, 60, "the scene must show a highlight for this test to mean anything")

    def test_occluded_floor_point_gets_only_ambient(self):
        light = {"type": "point", "position": [1.0, 6.0, -1.0], "intensity": [1, 1, 1]}
        camera = {"eye": [0, 3, -6], "look_at": [0, 0, 0], "fov_y_deg": 45}
        floor = quad([-4, 0, -4], [-4, 0, 4], [4, 0, 4], [4, 0, -4], "floor")
        ball = {"type": "sphere", "center": [0, 1, 0], "radius": 0.6, "material": "ball"}
        materials = {"floor": {"ka": [0.1, 0.15, 0.2], "kd": [0.8, 0.8, 0.8]}, "ball": {"kd": [0.9, 0.2, 0.2]}}
        s = scene(floor + [ball], materials, [light], camera=camera)
        image, _, model = self.assert_matches_model(s, 1)
        # Floor point on the line from the light through the ball's centre: in the umbra.
        direction = [c - p for c, p in zip(ball["center"], light["position"])]
        shadow_point = add(light["position"], mul(direction, -light["position"][1] / direction[1]))
        i, j = model.camera.pixel_of(shadow_point)
        self.assertEqual(image[j][i], srgb8_colour([0.1, 0.15, 0.2]))
        lit_i, lit_j = model.camera.pixel_of([2.5, 0, 0])
        self.assertGreater(image[lit_j][lit_i][0], image[j][i][0] + 50, "floor outside the shadow is lit")


class Reflection(PovRayCase):
    BACKGROUND = [0.1, 0.3, 0.9]

    def mirror_floor_scene(self):
        camera = {"eye": [0, 2, -6], "look_at": [0, 0, 0], "fov_y_deg": 45}
        floor = quad([-5, 0, -5], [-5, 0, 5], [5, 0, 5], [5, 0, -5], "mirror")
        ball = {"type": "sphere", "center": [0.5, 1.2, 1.0], "radius": 0.8, "material": "red"}
        materials = {"mirror": {"ka": [0, 0, 0], "kd": [0, 0, 0], "reflectivity": 0.9},
                     "red": {"ka": [0.8, 0.1, 0.05], "kd": [0, 0, 0]}}
        return scene(floor + [ball], materials, camera=camera, background=self.BACKGROUND), ball

    def test_mirror_floor_reflects_sphere_and_background(self):
        s, ball = self.mirror_floor_scene()
        image, _, model = self.assert_matches_model(s, 1)
        # The mirror image of the ball's centre is below the floor; its pixel sees 0.9 * ball colour.
        mirrored_centre = [ball["center"][0], -ball["center"][1], ball["center"][2]]
        i, j = model.camera.pixel_of(mirrored_centre)
        self.assertEqual(image[j][i], srgb8_colour([0.9 * 0.8, 0.9 * 0.1, 0.9 * 0.05]))
        # A floor pixel near the bottom-left corner reflects the background only.
        self.assertEqual(image[H - 2][1], srgb8_colour([0.9 * c for c in self.BACKGROUND]))

    def test_max_depth_limits_bounces_between_facing_mirrors(self):
        camera = {"eye": [0, 0, -3], "look_at": [1.0, 0.1, 0], "fov_y_deg": 60}
        walls = (quad([-2, -3, -6], [-2, 3, -6], [-2, 3, 6], [-2, -3, 6], "mirror")
                 + quad([2, -3, -6], [2, -3, 6], [2, 3, 6], [2, 3, -6], "mirror"))
        materials = {"mirror": {"ka": [0.05, 0.02, 0.0], "kd": [0, 0, 0], "reflectivity": 0.8}}
        s = scene(walls, materials, camera=camera, background=[0.9, 0.9, 0.9])
        images = {depth: self.assert_matches_model(s, 1, max_depth=depth)[0] for depth in (1, 3)}
        differing = sum(a != b for row1, row3 in zip(images[1], images[3]) for a, b in zip(row1, row3))
        self.assertGreater(differing, W * H // 8, "deeper bounces must change the image")


class Cylinders(PovRayCase):
    def test_capped_and_open_cylinders(self):
        camera = {"eye": [1, 3, -5], "look_at": [0, 0.3, 0], "fov_y_deg": 40}
        light = {"type": "point", "position": [-3, 6, -4], "intensity": [1, 1, 1]}
        materials = {"m": {"ka": [0.1, 0.1, 0.1], "kd": [0.3, 0.7, 0.5]}}
        for caps in (True, False):
            with self.subTest(caps=caps):
                tube = {"type": "cylinder", "base": [0, -0.5, 0], "top": [0.3, 1.0, 0.2], "radius": 0.8,
                        "caps": caps, "material": "m"}
                self.assert_matches_model(scene([tube], materials, [light], camera=camera,
                                                background=[0.2, 0.2, 0.2]), 1)


class Meshes(PovRayCase):
    def write_obj(self, text):
        with open(os.path.join(self.workdir, "model.obj"), "w") as f:
            f.write(text)

    def test_quad_placed_by_scale_then_rotations_then_translation(self):
        # The unit square in z = 0, written as one quad. By hand: scale [2, 1, 1],
        # then 180 deg about y ((x, y, z) -> (-x, y, -z)), then 90 deg about z
        # ((x, y) -> (-y, x)), then + [0.7, 0.2, 0]: (1, 0, 0) -> (2, 0, 0) ->
        # (-2, 0, 0) -> (0, -2, 0) -> (0.7, -1.8, 0), and so on for the others.
        self.write_obj("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n")
        mesh = {"type": "mesh", "file": "model.obj", "material": "m", "scale": [2, 1, 1],
                "rotate_deg": [0, 180, 90], "translate": [0.7, 0.2, 0]}
        corners = [[0.7, 0.2, 0], [0.7, -1.8, 0], [-0.3, -1.8, 0], [-0.3, 0.2, 0]]
        materials = {"m": {"ka": [0.1, 0.1, 0.1], "kd": [0.8, 0.6, 0.3]}}
        lights = [{"type": "point", "position": [-2, 3, -4], "intensity": [1, 1, 1]}]
        image = self.render(scene([mesh], materials, lights, background=[0.3, 0.3, 0.9]))
        expected = ReferenceScene(scene(quad(*corners, "m"), materials, lights, background=[0.3, 0.3, 0.9])).render()
        bad = [(i, j) for j in range(H) for i in range(W) if level_difference(image[j][i], expected[j][i]) > 1]
        self.assertEqual(bad[:8], [], f"{len(bad)} pixels off by more than one level")

    def test_smooth_normals_interpolated_after_the_inverse_transpose(self):
        # One triangle in z = 0 facing the camera, three different vertex
        # normals and a non-uniform scale: a normal n becomes normalize(n / s)
        # (the inverse transpose of a scale), not normalize(n * s).
        obj_normals = [[0.3, 0.0, -1.0], [-0.2, 0.3, -1.0], [0.0, -0.4, -1.0]]
        obj_vertices = [[-1.0, -1.0, 0.0], [1.0, -1.0, 0.0], [0.0, 1.0, 0.0]]
        scale = [2.0, 1.0, 1.0]
        self.write_obj("".join(f"v {x} {y} {z}\n" for x, y, z in obj_vertices) +
                       "".join(f"vn {x} {y} {z}\n" for x, y, z in obj_normals) + "f 1//1 2//2 3//3\n")
        ka, kd = [0.05, 0.05, 0.05], [0.9, 0.7, 0.5]
        light_position = [-3.0, 2.0, -4.0]
        mesh = {"type": "mesh", "file": "model.obj", "material": "m", "scale": scale, "smooth": True}
        image = self.render(scene([mesh], {"m": {"ka": ka, "kd": kd}},
                                  [{"type": "point", "position": light_position, "intensity": [1, 1, 1]}]))
        corners = [[c * s for c, s in zip(v, scale)] for v in obj_vertices]
        normals = [normalize([c / s for c, s in zip(n, scale)]) for n in obj_normals]
        camera = ReferenceScene(scene([], {})).camera
        checked = 0
        for j in range(H):
            for i in range(W):
                origin, direction = camera.ray(i, j)
                p = add(origin, mul(direction, -origin[2] / direction[2]))  # the plane z = 0
                b = barycentric_xy(p, corners)
                if min(b) < 0.03:
                    continue  # outside, or too near an edge for a pixel-centre comparison
                n = normalize(add(add(mul(normals[0], b[0]), mul(normals[1], b[1])), mul(normals[2], b[2])))
                lambert = max(0.0, dot(n, normalize(sub(light_position, p))))
                expected = srgb8_colour([a + d * lambert for a, d in zip(ka, kd)])
                self.assertLessEqual(level_difference(image[j][i], expected), 1, f"pixel ({i}, {j})")
                checked += 1
        self.assertGreater(checked, W * H // 8)


def barycentric_xy(p, corners):
    """Barycentric weights of p in a triangle of the plane z = 0 (Cramer's rule on x and y)."""
    (x0, y0, _), (x1, y1, _), (x2, y2, _) = corners
    det = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0)
    b1 = ((p[0] - x0) * (y2 - y0) - (x2 - x0) * (p[1] - y0)) / det
    b2 = ((x1 - x0) * (p[1] - y0) - (p[0] - x0) * (y1 - y0)) / det
    return [1.0 - b1 - b2, b1, b2]


class ExampleScene(PovRayCase):
    def test_readme_scene(self):
        s = {"version": 1,
             "camera": {"eye": [0, 1.5, -6], "look_at": [0, 0.7, 0], "up": [0, 1, 0], "fov_y_deg": 35},
             "render": {"width": W, "height": H, "max_depth": 5, "background": [0, 0, 0], "ambient": [1, 1, 1]},
             "methods": {"ignored": True},
             "lights": [{"type": "point", "position": [4, 8, -6], "intensity": [1, 1, 1]}],
             "materials": {"mirror": {"ka": [0.1, 0.1, 0.1], "kd": [0.5, 0.5, 0.5], "ks": [0.6, 0.6, 0.6],
                                      "shininess": 100, "reflectivity": 0.8}},
             "objects": [
                 {"type": "sphere", "center": [0, 1, 0], "radius": 1, "material": "mirror"},
                 {"type": "triangle", "vertices": [[-3, 0, 3], [-1, 0, 3], [-2, 2.5, 3.5]], "material": "mirror"},
                 {"type": "cylinder", "base": [1.2, 0, -1.8], "top": [1.2, 1.2, -1.8], "radius": 0.35,
                  "caps": True, "material": "mirror"}]}
        self.assert_matches_model(s, 2)


class CommandLine(PovRayCase):
    def test_overrides_and_printed_command_render_at_the_requested_size(self):
        scene_path = os.path.join(self.workdir, "in.json")
        pov_path = os.path.join(self.workdir, "out.pov")
        s = scene([{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "m"}], {"m": {}})
        with open(scene_path, "w") as f:
            f.write(json.dumps(s))
        printed = subprocess.run([sys.executable, SCRIPT, scene_path, "-o", pov_path, "--width", "20",
                                  "--height", "10", "--max-depth", "2", "--print-command"],
                                 capture_output=True, text=True, check=True).stdout.strip()
        for option in ("+W20", "+H10", "-A", "File_Gamma=sRGB", f"+I{pov_path}"):
            self.assertIn(option, printed.split())
        with open(pov_path) as f:
            self.assertIn("max_trace_level 3", f.read())
        subprocess.run(printed, shell=True, cwd=self.workdir, capture_output=True, check=True)
        self.assertEqual(read_png_rgb8(os.path.join(self.workdir, "out.png"))[:2], (20, 10))

    def test_rendering_at_another_size_is_refused(self):
        pov_path = os.path.join(self.workdir, "out.pov")
        with open(pov_path, "w") as f:
            f.write(scene2pov.scene_to_pov(scene([], {}), "test.json"))
        command = scene2pov.povray_command(pov_path, os.path.join(self.workdir, "out.png"), W + 1, H)
        self.assertNotEqual(subprocess.run(command, capture_output=True).returncode, 0)


class UnexportableScenes(unittest.TestCase):
    def assert_rejected(self, scene_json, *fragments):
        with self.assertRaises(scene2pov.SceneError) as caught:
            scene2pov.scene_to_pov(scene_json, "bad.json")
        for fragment in ("bad.json",) + fragments:
            self.assertIn(fragment, str(caught.exception))

    def test_non_grey_specular(self):
        self.assert_rejected(scene([], {"shiny": {"ks": [0.5, 0.4, 0.5]}}), "materials.shiny.ks", "non-grey")

    def assert_mesh_rejected(self, obj_text, *fragments, **mesh_keys):
        with tempfile.TemporaryDirectory() as workdir:
            with open(os.path.join(workdir, "x.obj"), "w") as f:
                f.write(obj_text)
            mesh = dict({"type": "mesh", "file": "x.obj", "material": "m"}, **mesh_keys)
            with self.assertRaises(scene2pov.SceneError) as caught:
                scene2pov.scene_to_pov(scene([mesh], {"m": {}}), "bad.json", scene_dir=workdir)
        for fragment in ("bad.json", "objects[0]") + fragments:
            self.assertIn(fragment, str(caught.exception))

    def test_missing_mesh_file(self):
        self.assert_rejected(scene([{"type": "mesh", "file": "nowhere.obj", "material": "m"}], {"m": {}}),
                             "objects[0].file", "nowhere.obj")

    def test_face_beyond_the_vertices(self):
        self.assert_mesh_rejected("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "x.obj:4", "does not exist")

    def test_non_finite_vertex(self):
        self.assert_mesh_rejected("v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n", "x.obj:2", "finite")

    def test_polygon_beyond_a_quad(self):
        self.assert_mesh_rejected("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv -1 0 0\nf 1 2 3 4 5\n",
                                  "x.obj:6", "5 corners")

    def test_smooth_without_vertex_normals(self):
        self.assert_mesh_rejected("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "objects[0].smooth", "vn",
                                  smooth=True)

    def test_non_positive_scale(self):
        self.assert_mesh_rejected("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "objects[0].scale", scale=[1, 0, 1])

    def test_unknown_material(self):
        sphere = {"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "nope"}
        self.assert_rejected(scene([sphere], {"m": {}}), "objects[0].material", "'nope'")

    def test_defaults_fill_omitted_keys(self):
        s = {"version": 1, "camera": {"eye": [0, 0, -5], "look_at": [0, 0, 0]},
             "materials": {"m": {}}, "objects": []}
        pov = scene2pov.scene_to_pov(copy.deepcopy(s), "defaults.json")
        self.assertIn("image_width != 640 | image_height != 480", pov)
        self.assertIn("max_trace_level 6", pov)
        self.assertIn("pigment { rgb <0.7, 0.7, 0.7> }", pov)


if __name__ == "__main__":
    unittest.main()
