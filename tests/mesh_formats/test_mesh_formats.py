"""Meshes in every format the scene reads, through the real `raytrace` binary:
files written by hand from the formats' specifications (mesh_files.py), their
triangle counts and bounds checked against what the files themselves say,
and every bad file refused with exit 2 and one error line naming it.

Usage: test_mesh_formats.py RAYTRACE
"""

import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import mesh_files as mf  # noqa: E402

RAYTRACE = None
EXIT_BAD_INPUT = 2  # docs/cli.md


class MeshScene:
    """A scratch folder holding a scene with one mesh object and its files."""

    def __init__(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = self.tmp.name

    def write(self, name, data):
        with open(os.path.join(self.dir, name), "wb") as f:
            f.write(data if isinstance(data, bytes) else data.encode())

    def scene(self, mesh_file, **keys):
        obj = {"type": "mesh", "file": mesh_file, "material": "m", **keys}
        scene = {"camera": {"eye": [0, 0, -5], "look_at": [0, 0, 0]}, "materials": {"m": {}},
                 "lights": [{"type": "point", "position": [0, 5, -5]}], "objects": [obj]}
        path = os.path.join(self.dir, "scene.json")
        with open(path, "w") as f:
            json.dump(scene, f)
        return path

    def info(self, mesh_file, options=(), **keys):
        return subprocess.run([RAYTRACE, "info", self.scene(mesh_file, **keys), *options], capture_output=True,
                              text=True, timeout=60)


def triangles_and_bounds(done):
    count = int(re.search(r"^triangles\s+(\d+)$", done.stdout, re.M).group(1))
    m = re.search(r"^bounds\s+min \[(.*)\], max \[(.*)\]$", done.stdout, re.M)
    lo, hi = ([float(x) for x in g.split(",")] for g in m.groups())
    return count, lo, hi


def bounds_of(points):
    return [min(p[k] for p in points) for k in range(3)], [max(p[k] for p in points) for k in range(3)]


class Loads(unittest.TestCase):
    def setUp(self):
        self.s = MeshScene()

    def tearDown(self):
        self.s.tmp.cleanup()

    def check(self, name, data, triangles, points, **keys):
        self.s.write(name, data)
        done = self.s.info(name, **keys)
        self.assertEqual(done.returncode, 0, done.stderr)
        count, lo, hi = triangles_and_bounds(done)
        self.assertEqual(count, triangles)
        want_lo, want_hi = bounds_of(points)
        for got, want in zip(lo + hi, want_lo + want_hi):
            self.assertAlmostEqual(got, want, places=4)
        return done

    def test_binary_ply_little_endian(self):
        self.check("cube.ply", mf.ply_binary(mf.CUBE_VERTICES, mf.CUBE_FACES, "<"), mf.triangles_of(mf.CUBE_FACES),
                   mf.CUBE_VERTICES)

    def test_binary_ply_big_endian_with_an_extra_property(self):
        data = mf.ply_binary(mf.CUBE_VERTICES, mf.CUBE_FACES, ">", extra_vertex_property=True,
                             index_type=("i", "int"))
        self.check("cube.ply", data, mf.triangles_of(mf.CUBE_FACES), mf.CUBE_VERTICES)

    def test_ascii_ply_with_normals_for_smooth_shading(self):
        normals = [tuple(2 * c - 1 for c in v) for v in mf.CUBE_VERTICES]
        self.check("cube.ply", mf.ply_ascii(mf.CUBE_VERTICES, mf.CUBE_FACES, normals),
                   mf.triangles_of(mf.CUBE_FACES), mf.CUBE_VERTICES, smooth=True)

    def test_binary_ply_with_a_comment_among_the_elements(self):
        # The format allows comments anywhere in the header (assimp 5.2 misread the rest after one).
        data = mf.ply_binary(mf.CUBE_VERTICES, mf.CUBE_FACES)
        self.check("comment.ply", data.replace(b"property float y", b"comment y\nproperty float y", 1),
                   mf.triangles_of(mf.CUBE_FACES), mf.CUBE_VERTICES)

    def test_ascii_ply_with_a_note_before_the_elements(self):
        # Blender 2.4's exporter wrote "Created by Blender3D ..." on line 3, a line of no PLY
        # keyword (assimp's test model Wuson.ply has it); assimp reads it as a comment.
        data = mf.ply_ascii(mf.CUBE_VERTICES, mf.CUBE_FACES).replace(
            b"\nelement vertex", b"\nCreated by Blender3D 247 - www.blender.org\nelement vertex", 1)
        done = self.check("note.ply", data, mf.triangles_of(mf.CUBE_FACES), mf.CUBE_VERTICES)
        self.assertIn("note.ply:3: 1 header line(s) before the first element start with no PLY keyword; "
                      "read as comments", done.stderr)

    def test_ascii_stl_with_several_solids(self):
        cube = mf.cube_triangles()
        data = mf.stl_ascii([("first", cube[:5]), ("second", cube[5:]), ("third", [cube[0]])])
        facets = data.decode().count("facet normal")
        self.check("parts.stl", data, facets, mf.CUBE_VERTICES)

    def test_binary_stl_whose_header_begins_with_solid(self):
        cube = mf.cube_triangles()
        self.check("cube.stl", mf.stl_binary(cube), len(cube), mf.CUBE_VERTICES)

    def test_transform_keys_apply_after_the_files_own_placement(self):
        cube = mf.cube_triangles()
        moved = [(2 * x + 1, 2 * y + 1, 2 * z + 1) for x, y, z in mf.CUBE_VERTICES]
        self.check("cube.stl", mf.stl_binary(cube), len(cube), moved, scale=2, translate=[1, 1, 1])

    def test_gltf_nested_node_transforms_with_a_separate_buffer(self):
        self.s.write("tri.bin", mf.gltf_buffer())
        doc = mf.gltf_json("tri.bin", len(mf.gltf_buffer()))
        done = self.check("tri.gltf", json.dumps(doc), 1, mf.gltf_world_triangle())
        self.assertIn("1 camera(s) and 0 light(s) are ignored", done.stderr)

    def test_gltf_with_an_embedded_data_uri(self):
        self.check("tri.gltf", mf.gltf_embedded(with_camera=False), 1, mf.gltf_world_triangle())

    def test_glb(self):
        self.check("tri.glb", mf.glb({"with_camera": False}), 1, mf.gltf_world_triangle())

    def test_obj_with_materials_polygons_negative_indices_and_a_missing_mtl(self):
        self.s.write("present.mtl", mf.PRESENT_MTL)
        points = [tuple(float(c) for c in line.split()[1:]) for line in mf.OBJ_WITH_MATERIALS.splitlines()
                  if line.startswith("v ")]
        done = self.check("model.obj", mf.OBJ_WITH_MATERIALS, mf.triangles_of([[0] * n for n in mf.OBJ_FACES]),
                          points)
        self.assertIn("mtllib absent.mtl: no such material file", done.stderr)
        self.assertIn("usemtl 'Default' names no material of its .mtl", done.stderr)
        self.assertNotIn("'Red'", done.stderr)


    def test_info_lists_the_files_own_materials(self):
        self.s.write("present.mtl", mf.PRESENT_MTL)
        self.s.write("red.obj", "mtllib present.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl Red\nf 1 2 3\n")
        done = self.s.info("red.obj", file_materials=True)
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertRegex(done.stdout, r"(?m)^materials\s+2\n  from red\.obj: Red$")
        self.s.write("red.obj", "mtllib absent.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl Red\nf 1 2 3\n")
        done = self.s.info("red.obj", file_materials=True)
        self.assertEqual(done.returncode, EXIT_BAD_INPUT, done.stderr)
        self.assertIn("red.obj: mtllib absent.mtl: no such material file", done.stderr)


class GltfMaterials(unittest.TestCase):
    """file_materials on a glTF: its metallic-roughness materials as scene materials (gltf_material.h)."""

    def setUp(self):
        self.s = MeshScene()
        self.addCleanup(self.s.tmp.cleanup)

    def write_gltf(self, gold):
        doc = json.loads(mf.gltf_embedded(with_camera=False))
        primitive = doc["meshes"][0]["primitives"][0]
        # The same triangle twice: once with the file's material, once without one.
        doc["meshes"][0]["primitives"] = [dict(primitive, material=0), dict(primitive)]
        doc["materials"] = [{"name": "Gold", "pbrMetallicRoughness": gold}]
        self.s.write("tri.gltf", json.dumps(doc))

    def test_listed_with_the_file_materials_key_and_not_without(self):
        self.write_gltf({"baseColorFactor": [1, 0.8, 0.3, 1], "metallicFactor": 1, "roughnessFactor": 0.2})
        done = self.s.info("tri.gltf", file_materials=True)
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertRegex(done.stdout, r"(?m)^triangles\s+2$")
        self.assertRegex(done.stdout, r"(?m)^materials\s+2\n  from tri\.gltf: Gold$")
        done = self.s.info("tri.gltf")
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertRegex(done.stdout, r"(?m)^materials\s+1$")

    def test_each_face_takes_the_material_its_primitive_names(self):
        doc = json.loads(mf.gltf_embedded(with_camera=False))
        doc["meshes"][0]["primitives"][0]["material"] = 1
        doc["materials"] = [{"name": "Unused"}, {"name": "Used"}]
        self.s.write("tri.gltf", json.dumps(doc))
        done = self.s.info("tri.gltf", file_materials=True)
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertRegex(done.stdout, r"(?m)^materials\s+2\n  from tri\.gltf: Used$")

    def test_a_factor_outside_its_range_names_the_material(self):
        # glTF 2.0 §5.22: each factor lies in [0, 1]; the file's value reaches the mapping unchanged.
        self.write_gltf({"metallicFactor": 1.5})
        done = self.s.info("tri.gltf", file_materials=True)
        self.assertEqual(done.returncode, EXIT_BAD_INPUT, done.stderr)
        self.assertIn('tri.gltf: material "Gold": metallicFactor must be in [0, 1]', done.stderr)

    def test_refused_for_a_format_without_materials(self):
        self.s.write("cube.stl", mf.stl_binary(mf.cube_triangles()))
        done = self.s.info("cube.stl", file_materials=True)
        self.assertEqual(done.returncode, EXIT_BAD_INPUT, done.stderr)
        self.assertIn("objects[0].file_materials: takes an OBJ's .mtl or a glTF's materials", done.stderr)


class PaysNothingWithoutSuchAMesh(unittest.TestCase):
    """assimp is a dlopen'ed module: never linked, loaded only for a .stl/.gltf/.glb mesh (PLY is read in-process)."""

    def loaded_objects(self, args):
        done = subprocess.run([RAYTRACE, *args], capture_output=True, text=True, timeout=60,
                              env=dict(os.environ, LD_DEBUG="files"))
        return done.stderr

    def test_version_and_obj_and_ply_scenes_never_load_the_mesh_module(self):
        s = MeshScene()
        self.addCleanup(s.tmp.cleanup)
        s.write("quad.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\n")
        s.write("cube.ply", mf.ply_binary(mf.CUBE_VERTICES, mf.CUBE_FACES))
        self.assertNotIn("raytrace-mesh.so", self.loaded_objects(["info", s.scene("cube.ply")]))
        s.write("cube.stl", mf.stl_binary(mf.cube_triangles()))
        self.assertNotIn("raytrace-mesh.so", self.loaded_objects(["--version"]))
        self.assertNotIn("libassimp", self.loaded_objects(["--version"]))
        self.assertNotIn("raytrace-mesh.so", self.loaded_objects(["info", s.scene("quad.obj")]))
        self.assertIn("raytrace-mesh.so", self.loaded_objects(["info", s.scene("cube.stl")]))


    def test_a_missing_module_is_a_failure_naming_it(self):
        s = MeshScene()
        self.addCleanup(s.tmp.cleanup)
        s.write("cube.stl", mf.stl_binary(mf.cube_triangles()))
        alone = os.path.join(s.dir, "raytrace")
        shutil.copy(RAYTRACE, alone)  # without the raytrace-mesh.so beside it
        done = subprocess.run([alone, "info", s.scene("cube.stl")], capture_output=True, text=True, timeout=60)
        self.assertEqual(done.returncode, 1, done.stderr)  # an installation fault, not bad input
        module = os.path.join(s.dir, "raytrace-mesh.so")
        self.assertIn(f"cube.stl: cannot read it: {module}: mesh reader module not found", done.stderr)


class Refused(unittest.TestCase):
    """Each bad file: exit 2, one error line that names the mesh file."""

    def setUp(self):
        self.s = MeshScene()

    def tearDown(self):
        self.s.tmp.cleanup()

    def refused(self, name, data, fragment, extra_files=(), options=()):
        self.s.write(name, data)
        for other, other_data in extra_files:
            self.s.write(other, other_data)
        done = self.s.info(name, options)
        self.assertEqual(done.returncode, EXIT_BAD_INPUT, f"{name}: {done.stdout} {done.stderr}")
        lines = done.stderr.splitlines()
        self.assertEqual(len(lines), 1, done.stderr)
        self.assertIn(f"objects[0].file: {name}", lines[0])
        self.assertIn(fragment, lines[0])

    def test_truncated_binary_ply(self):
        data = mf.ply_binary(mf.CUBE_VERTICES, mf.CUBE_FACES)
        self.refused("cut.ply", data[:-7], f"byte {len(data) - 17}: face 6 of the 6 the header declares runs past")

    def test_binary_ply_whose_vertex_count_lies(self):
        self.refused("lie.ply", mf.ply_binary(mf.CUBE_VERTICES, mf.CUBE_FACES, vertex_count=100), "runs past the end")

    def test_ascii_ply_whose_face_count_lies(self):
        data = mf.ply_ascii(mf.CUBE_VERTICES, mf.CUBE_FACES).replace(b"element face 6", b"element face 7")
        self.refused("lie.ply", data, "face 7 of the 7 the header declares is missing")

    def test_ply_face_naming_a_missing_vertex(self):
        faces = mf.CUBE_FACES[:-1] + [(0, 4, 7, 8)]
        self.refused("past.ply", mf.ply_binary(mf.CUBE_VERTICES, faces), "face 6 refers to vertex 8, which does not exist")

    def test_ply_face_of_two_corners(self):
        faces = mf.CUBE_FACES[:-1] + [(0, 4)]
        self.refused("line.ply", mf.ply_binary(mf.CUBE_VERTICES, faces), "face 6 has 2 corner(s)")

    def test_ply_without_face_indices(self):
        # Six vertices and no face list the reader knows (a misspelt one, or none): a
        # PLY's vertices are not a triangle soup, so it has no triangles. Found by the
        # mesh fuzzer: the renderer loaded such a file as an empty mesh.
        six = mf.CUBE_VERTICES[:6]
        misspelt = mf.ply_binary(six, mf.CUBE_FACES).replace(b"vertex_indices", b"vertex_)ndices")
        self.refused("misspelt.ply", misspelt, "misspelt.ply: the mesh has no triangles")
        self.refused("none.ply", mf.ply_ascii(six, []), "none.ply: the mesh has no triangles")

    def test_ply_negative_index(self):
        faces = mf.CUBE_FACES[:-1] + [(0, 4, -1)]
        self.refused("neg.ply", mf.ply_binary(mf.CUBE_VERTICES, faces, index_type=("i", "int")),
                     "face 6 refers to vertex -1")

    def test_ascii_ply_index_past_2_to_the_32(self):
        # 4294967299 = 2^32 + 3: read into 32 bits it would wrap to vertex 3.
        data = mf.ply_ascii(mf.CUBE_VERTICES, [(), ()], face_text=["3 0 1 2", "3 0 2 4294967299"])
        line = data.decode().splitlines().index("3 0 2 4294967299") + 1
        self.refused("wrap.ply", data, f"wrap.ply:{line}: face 2 refers to vertex 4294967299, which does not exist (8 vertices)")

    def test_ply_header_with_an_unknown_keyword(self):
        data = mf.ply_binary(mf.CUBE_VERTICES, mf.CUBE_FACES)
        self.refused("stray.ply", data.replace(b"property float y", b"ply\nproperty float y", 1),
                     "stray.ply:6: \"ply\" is not a PLY header keyword")

    def test_ascii_ply_coordinate_that_is_not_a_number(self):
        data = mf.ply_ascii(mf.CUBE_VERTICES, mf.CUBE_FACES).replace(b"end_header\n0 0 0", b"end_header\n0 zero 0", 1)
        line = data.decode().splitlines().index("0 zero 0") + 1
        self.refused("word.ply", data, f"word.ply:{line}: vertex 1: \"zero\" is not a number")

    def test_ascii_ply_with_a_nul_byte(self):
        data = mf.ply_ascii(mf.CUBE_VERTICES, mf.CUBE_FACES)
        self.refused("nul.ply", data.replace(b"end_header\n0 0 0", b"end_header\n0 \0 0", 1), "nul.ply:10: NUL byte")

    def test_truncated_binary_stl(self):
        self.refused("cut.stl", mf.stl_binary(mf.cube_triangles())[:-10], "the count at byte 80 does not match")

    def test_binary_stl_whose_count_lies(self):
        self.refused("lie.stl", mf.stl_binary(mf.cube_triangles(), count=13), "does not match")

    def test_content_of_another_format(self):
        self.refused("cube.stl", mf.ply_binary(mf.CUBE_VERTICES, mf.CUBE_FACES),
                     "the content is a PLY file (.ply), not an STL file (.stl)")
        self.refused("cube.obj", mf.glb(), "the content is a binary glTF file (.glb), not an OBJ file (.obj)")

    def test_gltf_accessor_past_its_buffer(self):
        data = mf.gltf_buffer()
        self.refused("long.gltf", json.dumps(mf.gltf_json("tri.bin", len(data), accessor_count=1000)), "",
                     [("tri.bin", data)])

    def test_gltf_index_past_the_vertices(self):
        data = mf.gltf_buffer(indices=(0, 1, 3))
        self.refused("idx.gltf", json.dumps(mf.gltf_json("tri.bin", len(data), index_max=3)), "",
                     [("tri.bin", data)])

    def test_gltf_buffer_missing(self):
        data = mf.gltf_buffer()
        self.refused("gone.gltf", json.dumps(mf.gltf_json("gone.bin", len(data))), "gone.bin: no such file")

    def test_gltf_buffer_outside_the_scenes_folder(self):
        uri = "../" * (self.s.dir.count("/") + 1) + "etc/hostname"
        self.refused("out.gltf", json.dumps(mf.gltf_json(uri, 42)),
                     "resolves to /etc/hostname, outside the folders this scene may read")

    def test_gltf_buffer_that_is_a_device(self):
        uri = "../" * (self.s.dir.count("/") + 1) + "dev/zero"
        self.refused("dev.gltf", json.dumps(mf.gltf_json(uri, 42)), "/dev/zero: is a character device",
                     options=["--allow-read", "/dev"])

    def test_smooth_without_the_files_normals(self):
        self.s.write("flat.ply", mf.ply_binary(mf.CUBE_VERTICES, mf.CUBE_FACES))
        done = self.s.info("flat.ply", smooth=True)
        self.assertEqual(done.returncode, EXIT_BAD_INPUT, done.stderr)
        self.assertIn("flat.ply: \"smooth\": true needs the file's vertex normals", done.stderr)

    def test_no_triangles(self):
        self.refused("empty.stl", mf.stl_binary([]), "")


if __name__ == "__main__":
    RAYTRACE = sys.argv.pop(1)
    unittest.main(verbosity=2)
