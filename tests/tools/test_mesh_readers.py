"""tools/obj_reader.py's PLY and .mtl readers (what scene2pov exports for the
POV-Ray oracle) against files written from the formats' specifications
(tests/mesh_formats/mesh_files.py), counts and values from those files."""

import os
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
sys.path[:0] = [os.path.join(REPO, "tools"), os.path.join(REPO, "tests", "mesh_formats")]
import mesh_files as mf  # noqa: E402
from obj_reader import ObjError, read_mtl, read_obj_with_materials, read_ply  # noqa: E402

TRIANGLES = [(0, 1, 2), (0, 2, 3), (4, 5, 6)]


class PlyAndMtl(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.addCleanup(self.dir.cleanup)

    def write(self, name, data):
        path = os.path.join(self.dir.name, name)
        with open(path, "wb") as f:
            f.write(data if isinstance(data, bytes) else data.encode())
        return path

    def test_every_ply_encoding_reads_the_same_triangles(self):
        for name, data in (("le.ply", mf.ply_binary(mf.CUBE_VERTICES, TRIANGLES, "<")),
                           ("be.ply", mf.ply_binary(mf.CUBE_VERTICES, TRIANGLES, ">", extra_vertex_property=True)),
                           ("ascii.ply", mf.ply_ascii(mf.CUBE_VERTICES, TRIANGLES))):
            positions, normals, triangles = read_ply(self.write(name, data), name)
            self.assertEqual(positions, [list(map(float, v)) for v in mf.CUBE_VERTICES], name)
            self.assertEqual(normals, [])
            self.assertEqual([[v for v, _ in t] for t in triangles], [list(t) for t in TRIANGLES], name)

    def test_ply_polygons_are_refused_not_split_differently(self):
        with self.assertRaises(ObjError):
            read_ply(self.write("quads.ply", mf.ply_binary(mf.CUBE_VERTICES, mf.CUBE_FACES)), "quads.ply")

    def test_mtl_terms_map_as_the_scene_format_states(self):
        path = self.write("m.mtl", "newmtl A\nKd 0.5 0.25 0\nKs 0.3 0.6 0.3\nNs 20\nd 0.75\nNi 1.4\nillum 5\n"
                                   "newmtl B\nTr 0.2\nillum 2\nNi 0\n")
        m = read_mtl(path, "m.mtl")
        self.assertEqual(m["A"]["kd"], [0.5, 0.25, 0.0])
        self.assertEqual(m["A"]["shininess"], 20.0)
        self.assertAlmostEqual(m["A"]["transparency"], 0.25)
        self.assertEqual(m["A"]["ior"], 1.4)
        self.assertEqual(m["A"]["reflectivity"], 0.6)  # illum 5 reflects: the largest of Ks
        self.assertAlmostEqual(m["B"]["transparency"], 0.2)
        self.assertEqual(m["B"]["reflectivity"], 0.0)
        self.assertEqual(m["B"]["ior"], 1.0)

    def test_obj_triangles_carry_their_usemtl(self):
        _, _, triangles, materials, mtl_files = read_obj_with_materials(
            self.write("x.obj", "mtllib a.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nusemtl Red\nf 1 3 2\n"), "x.obj")
        self.assertEqual(materials, [None, "Red"])
        self.assertEqual(mtl_files, ["a.mtl"])
        self.assertEqual(len(triangles), 2)


if __name__ == "__main__":
    unittest.main()
