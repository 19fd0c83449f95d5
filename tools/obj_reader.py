"""Wavefront OBJ faces as host/scene/mesh_loader.cpp reads them (through tinyobjloader).

Used by tools/scene2pov.py to export mesh objects. Only v, vn and f records
matter; everything else (texture coordinates, groups, materials) is ignored,
as it is by our loader.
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
    """(positions, normals, triangles) of the OBJ file at path; file_name is how errors name it.

    Each triangle is three (position index, normal index or None) corners.
    Quads are split as tinyobjloader splits them. Larger polygons are
    refused: tinyobjloader ear-clips them, and a second ear clipper here could
    cut them differently.
    """
    positions, normals, triangles = [], [], []
    try:
        with open(path, encoding="utf-8") as f:
            lines = f.read().split("\n")
    except (OSError, UnicodeDecodeError) as error:
        raise ObjError(f"{file_name}: {error}") from None
    for line_number, line in enumerate(lines, 1):
        fields = line.split()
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
        triangles += [corners] if len(corners) == 3 else split_quad(corners, positions)
    if not triangles:
        raise ObjError(f"{file_name}: the mesh has no faces")
    return positions, normals, triangles
