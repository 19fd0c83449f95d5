"""Mesh files written here by hand, from each format's specification, with
the counts and coordinates an independent reader expects of them: the PLY
header's element counts, the STL facets, the glTF node graph composed by
numpy-free matrix code below. Shared by the CLI tests and the fuzz seeds.

PLY: paulbourke.net/dataformats/ply; STL: the 3D Systems StereoLithography
Interface Specification (1989); glTF 2.0: registry.khronos.org/glTF/specs/2.0.
"""

import base64
import json
import struct

# A unit cube, its six faces as quads (counter-clockwise seen from outside).
CUBE_VERTICES = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)]
CUBE_FACES = [(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (2, 3, 7, 6), (1, 2, 6, 5), (0, 4, 7, 3)]


def triangles_of(faces):
    """A polygon of n corners is n - 2 triangles."""
    return sum(len(f) - 2 for f in faces)


def ply_binary(vertices, faces, endian="<", extra_vertex_property=False, index_type=("I", "uint"),
               vertex_count=None):
    """Binary PLY; `vertex_count` may lie about len(vertices)."""
    order = "binary_little_endian" if endian == "<" else "binary_big_endian"
    fmt, name = index_type
    header = ["ply", f"format {order} 1.0", "comment written by tests/mesh_formats/mesh_files.py",
              f"element vertex {len(vertices) if vertex_count is None else vertex_count}",
              "property float x", "property float y", "property float z"]
    if extra_vertex_property:
        header.append("property uchar red")
    header += [f"element face {len(faces)}", f"property list uchar {name} vertex_indices", "end_header"]
    body = b""
    for v in vertices:
        body += struct.pack(endian + "fff", *v)
        if extra_vertex_property:
            body += struct.pack(endian + "B", 200)
    for f in faces:
        body += struct.pack(endian + "B" + fmt * len(f), len(f), *f)
    return ("\n".join(header) + "\n").encode() + body


def ply_ascii(vertices, faces, normals=None, face_text=None):
    """ASCII PLY; `face_text` replaces the face lines verbatim (bad indices)."""
    header = ["ply", "format ascii 1.0", f"element vertex {len(vertices)}",
              "property float x", "property float y", "property float z"]
    if normals:
        header += ["property float nx", "property float ny", "property float nz"]
    header += [f"element face {len(faces)}", "property list uchar int vertex_indices", "end_header"]
    lines = []
    for i, v in enumerate(vertices):
        lines.append(" ".join(str(c) for c in v + (normals[i] if normals else ())))
    lines += face_text if face_text is not None else [" ".join(str(x) for x in (len(f),) + tuple(f)) for f in faces]
    return ("\n".join(header + lines) + "\n").encode()


def stl_ascii(solids):
    """Several solids in one file, each a list of triangles (3 vertices)."""
    out = []
    for name, tris in solids:
        out.append(f"solid {name}")
        for t in tris:
            out += ["  facet normal 0 0 0", "    outer loop"]
            out += [f"      vertex {x} {y} {z}" for x, y, z in t]
            out += ["    endloop", "  endfacet"]
        out.append(f"endsolid {name}")
    return ("\n".join(out) + "\n").encode()


def stl_binary(tris, count=None, header=b"solid but binary: many writers begin so"):
    """80-byte header, uint32 facet count (may lie), 50 bytes per facet."""
    data = header.ljust(80, b" ")[:80] + struct.pack("<I", len(tris) if count is None else count)
    for t in tris:
        data += struct.pack("<3f", 0, 0, 0) + b"".join(struct.pack("<3f", *v) for v in t) + struct.pack("<H", 0)
    return data


def cube_triangles():
    return [tuple(CUBE_VERTICES[i] for i in (f[0], f[k], f[k + 1])) for f in CUBE_FACES for k in (1, 2)]


# glTF: one triangle, placed by a node inside a node.
GLTF_TRIANGLE = [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0)]
GLTF_OUTER = {"translation": [10.0, 0.0, 0.0]}
GLTF_INNER = {"scale": [2.0, 3.0, 1.0], "translation": [0.0, 0.0, 5.0]}


def node_matrix(node):
    """T * R * S of a node with translation and scale only (spec §5.25), row-major."""
    t = node.get("translation", [0, 0, 0])
    s = node.get("scale", [1, 1, 1])
    return [[s[0], 0, 0, t[0]], [0, s[1], 0, t[1]], [0, 0, s[2], t[2]], [0, 0, 0, 1]]


def apply(m, p):
    return tuple(sum(m[r][c] * (list(p) + [1])[c] for c in range(4)) for r in range(3))


def compose(a, b):
    return [[sum(a[r][k] * b[k][c] for k in range(4)) for c in range(4)] for r in range(4)]


def gltf_world_triangle():
    """Where the triangle lands: outer node's matrix times inner's, times the point."""
    m = compose(node_matrix(GLTF_OUTER), node_matrix(GLTF_INNER))
    return [apply(m, p) for p in GLTF_TRIANGLE]


def gltf_buffer(indices=(0, 1, 2)):
    positions = b"".join(struct.pack("<3f", *p) for p in GLTF_TRIANGLE)
    return positions + struct.pack("<3H", *indices) + b"\0\0"


def gltf_json(uri, buffer_length, accessor_count=3, with_camera=True, index_max=2):
    doc = {
        "asset": {"version": "2.0", "generator": "tests/mesh_formats/mesh_files.py"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [dict(GLTF_OUTER, children=[1]), dict(GLTF_INNER, mesh=0)],
        "meshes": [{"name": "tri", "primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "mode": 4}]}],
        "buffers": [{"byteLength": buffer_length}],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36},
                        {"buffer": 0, "byteOffset": 36, "byteLength": 6}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": accessor_count, "type": "VEC3",
                       "min": [0, 0, 0], "max": [1, 1, 0]},
                      {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR",
                       "min": [0], "max": [index_max]}],
    }
    if uri is not None:
        doc["buffers"][0]["uri"] = uri
    if with_camera:
        doc["cameras"] = [{"type": "perspective", "perspective": {"yfov": 0.8, "znear": 0.1}}]
        doc["nodes"].append({"camera": 0})
        doc["scenes"][0]["nodes"].append(2)
    return doc


def gltf_embedded(**kwargs):
    data = gltf_buffer(**{k: v for k, v in kwargs.items() if k == "indices"})
    uri = "data:application/octet-stream;base64," + base64.b64encode(data).decode()
    return json.dumps(gltf_json(uri, len(data), **{k: v for k, v in kwargs.items() if k != "indices"})).encode()


def glb(doc_kwargs=None):
    """Binary glTF (spec §4.4): header, a JSON chunk, a BIN chunk, each 4-byte aligned."""
    data = gltf_buffer()
    doc = json.dumps(gltf_json(None, len(data), **(doc_kwargs or {}))).encode()
    doc += b" " * (-len(doc) % 4)
    data += b"\0" * (-len(data) % 4)
    body = struct.pack("<II", len(doc), 0x4E4F534A) + doc + struct.pack("<II", len(data), 0x004E4942) + data
    return struct.pack("<III", 0x46546C67, 2, 12 + len(body)) + body


# An OBJ as exporters write them: materials, groups, a polygon, negative
# (relative) indices, and an .mtl it names that is not there.
OBJ_WITH_MATERIALS = """# exported
mtllib present.mtl
mtllib absent.mtl
o square_and_pentagon
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
usemtl Red
f 1 2 3 4
v 2 0 0
v 3 0 0
v 3.5 1 0
v 2.5 1.5 0
v 1.8 1 0
usemtl Default
f -5 -4 -3 -2 -1
usemtl Red
f 1 2 3
"""
OBJ_FACES = [4, 5, 3]
PRESENT_MTL = "newmtl Red\nKa 0.1 0 0\nKd 0.8 0 0\nKs 0.5 0.5 0.5\nNs 20\nd 1\nillum 2\n"
