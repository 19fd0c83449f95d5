"""Mesh files as host/scene reads them: Wavefront OBJ (mesh_loader.cpp, through
tinyobjloader), with its .mtl materials for "file_materials"
(mtl_material.h), and PLY (mesh_library.cpp, through assimp), triangles only.

Used by tools/scene2pov.py to export mesh objects. Of an OBJ only v, vn, f,
usemtl and mtllib records matter; everything else (texture coordinates,
groups) is ignored, as it is by our loader.
"""

import math
import struct


class ObjError(Exception):
    """An OBJ file that cannot be read; the message names the file and line."""


def float32(x):
    """x rounded to the nearest float32, the precision tinyobjloader reads and compares in."""
    return struct.unpack("f", struct.pack("f", x))[0]


def split_quad(corners, positions):
    """tinyobjloader's two triangles for a quad: it cuts along the shorter diagonal, in float32."""
    p0, p1, p2, p3 = (positions[c[0]] for c in corners)
    diagonal02 = float32(sum(float32(float32(b - a) ** 2) for a, b in zip(p0, p2)))
    diagonal13 = float32(sum(float32(float32(b - a) ** 2) for a, b in zip(p1, p3)))
    c0, c1, c2, c3 = corners
    return [[c0, c1, c2], [c0, c2, c3]] if diagonal02 < diagonal13 else [[c0, c1, c3], [c1, c2, c3]]


def obj_index(field, count, what):
    """0-based index of an OBJ index field: they count from 1, negative ones back from the last record."""
    index = int(field)
    index = index - 1 if index > 0 else count + index
    if not 0 <= index < count:
        raise ValueError(f"face refers to a {what} that does not exist ({count} {what}s)")
    return index


def read_obj(path, file_name):
    """(positions, normals, triangles) of the OBJ file at path; file_name is how errors name it."""
    positions, normals, triangles, _, _ = read_obj_with_materials(path, file_name)
    return positions, normals, triangles


def read_obj_with_materials(path, file_name):
    """(positions, normals, triangles, triangle_materials, mtl_files) of the OBJ at path.

    Each triangle is three (position index, normal index or None) corners;
    triangle_materials holds each one's usemtl name (None before any);
    mtl_files the mtllib names, in order.
    Quads are split as tinyobjloader splits them. Larger polygons are
    refused: tinyobjloader ear-clips them, and a second ear clipper here could
    cut them differently.
    """
    positions, normals, triangles, materials, mtl_files = [], [], [], [], []
    material = None
    try:
        with open(path, encoding="utf-8") as f:
            lines = f.read().split("\n")
    except (OSError, UnicodeDecodeError) as error:
        raise ObjError(f"{file_name}: {error}") from None
    for line_number, line in enumerate(lines, 1):
        fields = line.split()
        if fields[:1] == ["usemtl"]:
            material = fields[1] if len(fields) > 1 else None
            continue
        if fields[:1] == ["mtllib"]:
            mtl_files += fields[1:]
            continue
        if not fields or fields[0] not in ("v", "vn", "f"):
            continue
        where = f"{file_name}:{line_number}"
        if fields[0] in ("v", "vn"):
            try:
                xyz = [float(c) for c in fields[1:4]]
            except ValueError:
                xyz = []
            if len(xyz) != 3 or not all(math.isfinite(c) for c in xyz):
                raise ObjError(f"{where}: expected three finite coordinates, got {line.strip()!r}")
            (positions if fields[0] == "v" else normals).append([float32(c) for c in xyz])
            continue
        corners = []
        for corner in fields[1:]:
            parts = corner.split("/")
            try:
                v = obj_index(parts[0], len(positions), "vertex")
                vn = obj_index(parts[2], len(normals), "normal") if len(parts) > 2 and parts[2] else None
            except ValueError as error:
                raise ObjError(f"{where}: bad face corner {corner!r}: {error}") from None
            corners.append((v, vn))
        if len(corners) < 3:
            raise ObjError(f"{where}: a face needs at least 3 corners")
        if len(corners) > 4:
            raise ObjError(f"{where}: a face of {len(corners)} corners cannot be exported (only triangles and quads)")
        new = [corners] if len(corners) == 3 else split_quad(corners, positions)
        triangles += new
        materials += [material] * len(new)
    if not triangles:
        raise ObjError(f"{file_name}: the mesh has no faces")
    return positions, normals, triangles, materials, mtl_files


def read_mtl(path, file_name):
    """{name: scene material} of an .mtl, by the mapping of host/scene/mtl_material.h
    (tinyobjloader's defaults where a term is absent: Ka 0, Kd 0, Ks 0, Ns 1, Ni 1, d 1, illum 0)."""
    try:
        with open(path, encoding="utf-8") as f:
            lines = f.read().split("\n")
    except (OSError, UnicodeDecodeError) as error:
        raise ObjError(f"{file_name}: {error}") from None
    terms, current = {}, None
    for line in lines:
        fields = line.split()
        if not fields:
            continue
        if fields[0] == "newmtl":
            current = terms.setdefault(fields[1], {})
        elif current is not None:
            current[fields[0]] = fields[1:]
    result = {}
    for name, t in terms.items():
        def number(key, default):
            return float(t[key][0]) if key in t else default

        def rgb(key):
            return [float(c) for c in t[key][:3]] if key in t else [0.0, 0.0, 0.0]
        opacity = number("d", 1.0 - number("Tr", 0.0))
        ior = number("Ni", 1.0)
        ks = rgb("Ks")
        result[name] = {"ka": rgb("Ka"), "kd": rgb("Kd"), "ks": ks, "shininess": number("Ns", 1.0),
                        "ior": ior if ior > 0 else 1.0, "transparency": 1.0 - opacity,
                        "reflectivity": max(ks) if 3 <= int(number("illum", 0)) <= 8 else 0.0}
    return result


def read_ply(path, file_name):
    """(positions, normals, triangles) of a PLY file (ASCII or binary, either byte order).

    Triangles are as read_obj's, a normal index equal to the position's where
    the file has nx ny nz. Faces of more than 3 corners are refused: assimp
    splits them, and a second splitter here could cut them differently.
    """
    import struct as st
    types = {"char": "b", "int8": "b", "uchar": "B", "uint8": "B", "short": "h", "int16": "h", "ushort": "H",
             "uint16": "H", "int": "i", "int32": "i", "uint": "I", "uint32": "I", "float": "f", "float32": "f",
             "double": "d", "float64": "d"}
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError as error:
        raise ObjError(f"{file_name}: {error}") from None
    end = data.find(b"end_header")
    if not data.startswith(b"ply") or end < 0:
        raise ObjError(f"{file_name}: not a PLY file")
    body = data.index(b"\n", end) + 1
    elements, fmt = [], None
    for line in data[:end].decode("ascii").splitlines():
        words = line.split()
        if words[:1] == ["format"]:
            fmt = words[1]
        elif words[:1] == ["element"]:
            elements.append((words[1], int(words[2]), []))
        elif words[:1] == ["property"]:
            elements[-1][2].append((words[-1], [types[w] for w in words[2:4]] if words[1] == "list"
                                    else types[words[1]]))
    rows = {}
    if fmt == "ascii":
        tokens = data[body:].split()
        at = 0
        for name, count, props in elements:
            for _ in range(count):
                row = {}
                for prop, kind in props:
                    if isinstance(kind, list):
                        n = int(tokens[at])
                        row[prop] = [int(x) for x in tokens[at + 1:at + 1 + n]]
                        at += 1 + n
                    else:
                        row[prop] = float(tokens[at])
                        at += 1
                rows.setdefault(name, []).append(row)
    else:
        order = "<" if fmt == "binary_little_endian" else ">"
        at = body
        for name, count, props in elements:
            for _ in range(count):
                row = {}
                for prop, kind in props:
                    if isinstance(kind, list):
                        (n,) = st.unpack_from(order + kind[0], data, at)
                        at += st.calcsize(kind[0])
                        row[prop] = list(st.unpack_from(order + kind[1] * n, data, at))
                        at += st.calcsize(kind[1]) * n
                    else:
                        (row[prop],) = st.unpack_from(order + kind, data, at)
                        at += st.calcsize(kind)
                rows.setdefault(name, []).append(row)
    vertices = rows.get("vertex", [])
    positions = [[float32(v["x"]), float32(v["y"]), float32(v["z"])] for v in vertices]
    has_normals = bool(vertices) and "nx" in vertices[0]
    normals = [[float32(v["nx"]), float32(v["ny"]), float32(v["nz"])] for v in vertices] if has_normals else []
    triangles = []
    for k, face in enumerate(rows.get("face", [])):
        corners = face.get("vertex_indices", face.get("vertex_index"))
        if len(corners) != 3:
            raise ObjError(f"{file_name}: face {k + 1} has {len(corners)} corners; only triangles can be exported")
        triangles.append([(c, c if has_normals else None) for c in corners])
    if not triangles:
        raise ObjError(f"{file_name}: the mesh has no faces")
    return positions, normals, triangles
