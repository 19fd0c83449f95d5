"""Scene JSON -> POV-Ray SDL for the benchmarks: tools/scene2pov.py plus mesh objects.

scene2pov does not export meshes yet, so mesh objects are taken out of the
scene, the rest goes through scene2pov unchanged, and each mesh is appended
as a mesh2 (one vertex array, one face array) with the same transform our
scene format defines: scale, then rotations about x, y, z (right-handed,
degrees), then translation. Our own coordinates pass through to POV-Ray as
they are (scene2pov's camera carries our basis), so no axis is mirrored.
"""

import json
import math
import os
import re
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))

import scene2pov  # noqa: E402  (tools/scene2pov.py)
from timing import run_timed_with_stderr  # noqa: E402

DEFAULT_POVRAY_THREADS = 2  # the reference machine: +WT2


def read_obj_triangles(path):
    """(vertices, triangles) of an OBJ file's 'v' and 'f' records, polygons fanned into triangles.

    The benchmarks only read OBJ files they generated themselves; everything
    but positions and faces (normals, texture coordinates, groups) is ignored.
    """
    vertices, triangles = [], []
    with open(path, encoding="utf-8") as f:
        for line_number, line in enumerate(f, 1):
            fields = line.split()
            if not fields:
                continue
            if fields[0] == "v":
                vertices.append([float(c) for c in fields[1:4]])
            elif fields[0] == "f":
                indices = []
                for corner in fields[1:]:
                    index = int(corner.split("/")[0])
                    indices.append(index - 1 if index > 0 else len(vertices) + index)
                if len(indices) < 3 or not all(0 <= i < len(vertices) for i in indices):
                    raise ValueError(f"{path}:{line_number}: bad face")
                triangles += [[indices[0], indices[k], indices[k + 1]] for k in range(1, len(indices) - 1)]
    return vertices, triangles


def transform_point(point, scale, rotate_deg, translate):
    x, y, z = (p * s for p, s in zip(point, scale))
    ax, ay, az = (math.radians(a) for a in rotate_deg)
    y, z = y * math.cos(ax) - z * math.sin(ax), y * math.sin(ax) + z * math.cos(ax)
    x, z = x * math.cos(ay) + z * math.sin(ay), -x * math.sin(ay) + z * math.cos(ay)
    x, y = x * math.cos(az) - y * math.sin(az), x * math.sin(az) + y * math.cos(az)
    return [x + translate[0], y + translate[1], z + translate[2]]


def mesh2_block(mesh, scene_dir):
    """A POV-Ray mesh2 for one of our mesh objects (geometric normals: 'smooth' is not exported)."""
    vertices, triangles = read_obj_triangles(os.path.join(scene_dir, mesh["file"]))
    scale = mesh.get("scale", 1.0)
    scale = [scale] * 3 if isinstance(scale, (int, float)) else scale
    rotate_deg = mesh.get("rotate_deg", [0, 0, 0])
    translate = mesh.get("translate", [0, 0, 0])
    placed = (transform_point(v, scale, rotate_deg, translate) for v in vertices)
    return "\n".join([
        "mesh2 {",
        f"  vertex_vectors {{ {len(vertices)},",
        ",\n".join("    " + scene2pov.pov_vector(v) for v in placed),
        "  }",
        f"  face_indices {{ {len(triangles)},",
        ",\n".join(f"    <{a}, {b}, {c}>" for a, b, c in triangles),
        "  }",
        f"  texture {{ material_{mesh['material']} }}",
        "}",
    ])


def export(scene_path, pov_path, width, height, max_depth):
    """Write POV-Ray SDL for scene_path at the given size and depth."""
    with open(scene_path, encoding="utf-8") as f:
        scene = json.load(f)
    meshes = [o for o in scene.get("objects", []) if o.get("type") == "mesh"]
    scene["objects"] = [o for o in scene.get("objects", []) if o.get("type") != "mesh"]
    text = scene2pov.scene_to_pov(scene, scene_path, width, height, max_depth)
    scene_dir = os.path.dirname(os.path.abspath(scene_path))
    with open(pov_path, "w", encoding="utf-8") as f:
        f.write(text)
        for mesh in meshes:
            f.write(mesh2_block(mesh, scene_dir) + "\n")


def command(pov_path, png_path, width, height, threads=DEFAULT_POVRAY_THREADS):
    """scene2pov's own POV-Ray command line, so the image matches ours pixel for pixel."""
    return scene2pov.povray_command(pov_path, png_path, width, height, threads)


def render_timed(pov_path, png_path, width, height, threads=DEFAULT_POVRAY_THREADS, cwd=None):
    """Render with POV-Ray; return {"wall", "parse", "trace"} seconds (the last two from its statistics)."""
    wall, stderr = run_timed_with_stderr(command(pov_path, png_path, width, height, threads), cwd=cwd)
    times = {"wall": wall}
    for key, title in (("parse", "Parse Time"), ("trace", "Trace Time")):
        match = re.search(title + r":.*\(([0-9.]+) seconds\)", stderr)
        if match:
            times[key] = float(match.group(1))
    return times
