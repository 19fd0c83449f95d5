"""Writes mesh_corpus/: seeds for the mesh fuzz target, each the format byte
mesh_fuzz_target.cpp reads (0 .ply, 1 .stl, 2 .gltf, 3 .glb; +4 "smooth")
followed by a file from tests/mesh_formats/mesh_files.py, good and bad.
Run it again after changing either: python3 tests/fuzz/make_mesh_corpus.py
"""

import json
import os
import sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "..", "mesh_formats"))
import mesh_files as mf  # noqa: E402

PLY, STL, GLTF, GLB, SMOOTH = 0, 1, 2, 3, 4
cube_ply = mf.ply_binary(mf.CUBE_VERTICES, mf.CUBE_FACES)
normals = [tuple(2 * c - 1 for c in v) for v in mf.CUBE_VERTICES]
seeds = {
    "ply_binary_le": (PLY, cube_ply),
    "ply_binary_be": (PLY, mf.ply_binary(mf.CUBE_VERTICES, mf.CUBE_FACES, ">", extra_vertex_property=True)),
    "ply_ascii_normals": (PLY | SMOOTH, mf.ply_ascii(mf.CUBE_VERTICES, mf.CUBE_FACES, normals)),
    "ply_truncated": (PLY, cube_ply[:-7]),
    "ply_count_lies": (PLY, mf.ply_binary(mf.CUBE_VERTICES, mf.CUBE_FACES, vertex_count=100)),
    "ply_index_past_2_32": (PLY, mf.ply_ascii(mf.CUBE_VERTICES, [()], face_text=["3 0 2 4294967299"])),
    "ply_face_of_two_corners": (PLY, mf.ply_binary(mf.CUBE_VERTICES, mf.CUBE_FACES[:-1] + [(0, 4)])),
    "ply_negative_index": (PLY, mf.ply_binary(mf.CUBE_VERTICES, mf.CUBE_FACES[:-1] + [(0, 4, -1)],
                                              index_type=("i", "int"))),
    "ply_stray_header_line": (PLY, cube_ply.replace(b"property float y", b"ply\nproperty float y", 1)),
    "ply_comment_among_properties": (PLY, cube_ply.replace(b"property float y", b"comment y\nproperty float y", 1)),
    # Found by the fuzzer: no face list the reader knows, six vertices (once loaded as an empty mesh).
    "ply_without_face_indices": (PLY, mf.ply_binary(mf.CUBE_VERTICES[:6], mf.CUBE_FACES).replace(b"vertex_indices",
                                                                                                b"vertex_)ndices")),
    "stl_ascii_solids": (STL, mf.stl_ascii([("a", mf.cube_triangles()[:4]), ("b", mf.cube_triangles()[4:])])),
    "stl_binary": (STL, mf.stl_binary(mf.cube_triangles())),
    "stl_count_lies": (STL, mf.stl_binary(mf.cube_triangles(), count=13)),
    "gltf_embedded": (GLTF, mf.gltf_embedded()),
    "gltf_accessor_past_buffer": (GLTF, mf.gltf_embedded(accessor_count=1000)),
    "gltf_index_past_vertices": (GLTF, mf.gltf_embedded(indices=(0, 1, 3), index_max=3)),
    "gltf_missing_buffer": (GLTF, json.dumps(mf.gltf_json("gone.bin", 44)).encode()),
    "glb": (GLB, mf.glb()),
}
out = os.path.join(here, "mesh_corpus")
os.makedirs(out, exist_ok=True)
for name, (kind, data) in seeds.items():
    with open(os.path.join(out, name + ".seed"), "wb") as f:
        f.write(bytes([kind]) + data)
