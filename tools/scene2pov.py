#!/usr/bin/env python3
"""Export a scene JSON (version 1) to POV-Ray 3.7 SDL that renders the same image.

Usage:
  tools/scene2pov.py SCENE.json -o OUT.pov [--width W] [--height H] [--max-depth N]
                     [--print-command] [--png OUT.png] [--threads T]

POV-Ray is used as an independent image oracle and as a speed baseline, so the
export maps our shading model onto POV-Ray's exactly rather than approximately.
What was checked against POV-Ray 3.7.0.10 (Debian 12), see
tests/tools/test_scene2pov.py:

- Camera: POV-Ray's perspective camera shoots, for pixel (i, j), the ray
  direction + ((i + 0.5)/W - 0.5)*right + (0.5 - (j + 0.5)/H)*up
  (tracepixel.cpp, CreateCameraRay), with the vectors used as given when no
  look_at is parsed. Passing our own right-handed basis, scaled by
  2*tan(fov/2) (and by W/H for right), gives the same ray per pixel in our
  own coordinates, so no axis needs mirroring: POV-Ray's left-handedness is
  only a convention of look_at, rotate and the default camera.
- Output encoding: with assumed_gamma 1.0 and File_Gamma=sRGB, POV-Ray writes
  round(255 * srgb(clamp(c))) with the IEC 61966-2-1 piecewise curve (a one-off
  probe of 3072 random values was exact; a 2.2 power curve was off by up to 9
  levels). This build already defaults to sRGB for PNG; the option pins it.
- Shading: POV-Ray adds ambient*pigment*ambient_light + emission*pigment,
  diffuse*pigment*light*(n.l) and, for 'specular', specular*light*(n.h)^(1/roughness)
  with the light colour only (no pigment unless 'metallic'); reflection adds
  reflection*colour(reflected ray) with the normal flipped towards the ray;
  missed rays return the background; a ray at trace level >= max_trace_level
  returns black (trace.cpp). So kd -> pigment, ka -> ambient/pigment, ks ->
  specular, 1/shininess -> roughness, max_depth + 1 -> max_trace_level.
- Meshes: each mesh object becomes a mesh2 of its OBJ or PLY faces (tools/obj_reader.py
  reads them as our loader does) placed by our transform, and with "smooth"
  its transformed vertex normals as normal_vectors, which POV-Ray
  interpolates and normalizes as our kernel does.

Materials are mapped in texture_block alone; every material key goes there.

Model differences that cannot be mapped:
- POV-Ray skips a light entirely (specular too) where n.l < 1e-10; a model that
  adds ks*(n.h)^s for a light behind the surface differs there.
- 'specular' is one scalar, so a non-grey ks is rejected.
- Ambient is always multiplied by the pigment, so a channel with kd == 0 gets a
  stand-in pigment of ZERO_DIFFUSE_STANDIN and ambient ka/ZERO_DIFFUSE_STANDIN;
  the stray diffuse light that adds, at most ZERO_DIFFUSE_STANDIN * sum(I), is
  far below one 8-bit level.
- Shadow feelers ignore occluders within 1e-3 of the surface or of the light
  (SHADOW_TOLERANCE in trace.cpp).
- On smooth meshes our kernel lights a point only from lights on the front of
  its geometric normal and turns the smooth normal to that side; POV-Ray
  decides both with the smooth normal. Where the geometric normal faces away
  from a light that the smooth normal faces, POV-Ray lights the point and we
  do not (on scenes/mesh_knot.json at 240x135: 2 pixels, 16-18 levels).
"""

import argparse
import json
import math
import os
import shlex
import sys

from obj_reader import ObjError, read_mtl, read_obj_with_materials, read_ply

# Smallest pigment used for a colour channel whose kd is 0 (see module notes).
ZERO_DIFFUSE_STANDIN = 1e-6

# POV-Ray 3.7 clamps a larger max_trace_level to this, with only a parse warning.
POVRAY_MAX_TRACE_LEVEL = 256


class SceneError(Exception):
    """A scene that cannot be exported; the message names the file and JSON path."""


# ---------------------------------------------------------------- small vector helpers

def sub(a, b):
    return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]


def scale(a, s):
    return [a[0] * s, a[1] * s, a[2] * s]


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def normalize(a):
    length = math.sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2])
    return scale(a, 1.0 / length)


def pov_number(x):
    """Shortest text that reads back as the same double."""
    return repr(float(x))


def pov_vector(v):
    return "<" + ", ".join(pov_number(c) for c in v) + ">"


# ---------------------------------------------------------------- reading the JSON

class SceneReader:
    """Reads typed values from the scene JSON, naming the file and JSON path on error."""

    def __init__(self, source):
        self.source = source

    def fail(self, path, message):
        raise SceneError(f"{self.source}: {path}: {message}")

    def number(self, table, key, path, default=None):
        value = table.get(key, default)
        if value is None:
            self.fail(f"{path}.{key}", "missing number")
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            self.fail(f"{path}.{key}", f"expected a number, got {value!r}")
        return float(value)

    def vector(self, table, key, path, default=None):
        value = table.get(key, default)
        if value is None:
            self.fail(f"{path}.{key}", "missing 3-vector")
        if (not isinstance(value, list) or len(value) != 3
                or any(isinstance(c, bool) or not isinstance(c, (int, float)) for c in value)):
            self.fail(f"{path}.{key}", f"expected 3 numbers, got {value!r}")
        return [float(c) for c in value]

    def table(self, table, key, path, default=None):
        value = table.get(key, default)
        if not isinstance(value, dict):
            self.fail(f"{path}.{key}", f"expected an object, got {value!r}")
        return value

    def array(self, table, key, path):
        value = table.get(key, [])
        if not isinstance(value, list):
            self.fail(f"{path}.{key}", f"expected an array, got {value!r}")
        return value


# ---------------------------------------------------------------- scene parts

def camera_block(reader, camera, width, height):
    """POV-Ray camera whose per-pixel rays equal our pinhole camera's.

    Ours: d = normalize(f + a*tan(fov/2)*(W/H)*r + b*tan(fov/2)*u) with
    a = 2(i+0.5)/W - 1 and b = 1 - 2(j+0.5)/H. POV-Ray's perspective camera
    uses direction + x0*right + y0*up with x0 = a/2, y0 = b/2, so
    right = 2*tan(fov/2)*(W/H)*r and up = 2*tan(fov/2)*u.
    """
    eye = reader.vector(camera, "eye", "camera")
    look_at = reader.vector(camera, "look_at", "camera")
    up_hint = reader.vector(camera, "up", "camera", [0, 1, 0])
    fov_y_deg = reader.number(camera, "fov_y_deg", "camera", 45)
    if not 0.0 < fov_y_deg < 180.0:
        reader.fail("camera.fov_y_deg", f"must lie in (0, 180), got {fov_y_deg}")
    forward = sub(look_at, eye)
    if forward == [0.0, 0.0, 0.0]:
        reader.fail("camera.look_at", "equals camera.eye")
    forward = normalize(forward)
    right = cross(forward, up_hint)
    if max(abs(c) for c in right) < 1e-12:
        reader.fail("camera.up", "is parallel to the view direction")
    right = normalize(right)
    up = cross(right, forward)
    half_height = math.tan(math.radians(fov_y_deg) / 2.0)
    return "\n".join([
        "camera {",
        "  perspective",
        f"  location {pov_vector(eye)}",
        f"  direction {pov_vector(forward)}",
        f"  right {pov_vector(scale(right, 2.0 * half_height * width / height))}",
        f"  up {pov_vector(scale(up, 2.0 * half_height))}",
        "}",
    ])


def texture_block(reader, name, material):
    """POV-Ray texture reproducing our Phong material (mapping in the module notes)."""
    path = f"materials.{name}"
    ka = reader.vector(material, "ka", path, [0.1, 0.1, 0.1])
    kd = reader.vector(material, "kd", path, [0.7, 0.7, 0.7])
    ks = reader.vector(material, "ks", path, [0, 0, 0])
    shininess = reader.number(material, "shininess", path, 32)
    reflectivity = reader.number(material, "reflectivity", path, 0)
    if reader.number(material, "transparency", path, 0) > 0.0:
        reader.fail(f"{path}.transparency", "transparent materials cannot be exported: POV-Ray's transmit lets "
                    "shadow rays through and scales the local light by 1 - t, where ours keeps shadows opaque "
                    "and adds kt times the refracted colour")
    if min(ka + kd + ks) < 0.0 or reflectivity < 0.0:
        reader.fail(path, "ka, kd, ks and reflectivity must not be negative")
    if not ks[0] == ks[1] == ks[2]:
        reader.fail(f"{path}.ks", f"non-grey specular {ks} cannot be exported: POV-Ray 3.7 "
                    "'specular' is one scalar that scales the light colour")
    if ks[0] > 0.0 and shininess <= 0.0:
        reader.fail(f"{path}.shininess", f"must be positive, got {shininess}")
    pigment = [d if d > 0.0 else ZERO_DIFFUSE_STANDIN for d in kd]
    ambient = [a / p for a, p in zip(ka, pigment)]
    lines = [
        f"#declare material_{name} = texture {{",
        f"  pigment {{ rgb {pov_vector(pigment)} }}",
        "  finish {",
        f"    ambient rgb {pov_vector(ambient)}",
        "    emission 0",
        "    diffuse 1",
        "    brilliance 1",
    ]
    if ks[0] > 0.0:
        lines += [f"    specular {pov_number(ks[0])}", f"    roughness {pov_number(1.0 / shininess)}"]
    else:
        lines.append("    specular 0")
    lines += [
        "    phong 0",
        f"    reflection {{ {pov_number(reflectivity)} }}",
        "  }",
        "}",
    ]
    return "\n".join(lines)


def light_block(reader, light, index):
    path = f"lights[{index}]"
    if not isinstance(light, dict):
        reader.fail(path, f"expected an object, got {light!r}")
    kind = light.get("type", "point")
    if kind != "point":
        reader.fail(f"{path}.type", f"unsupported light type {kind!r}")
    position = reader.vector(light, "position", path)
    intensity = reader.vector(light, "intensity", path, [1, 1, 1])
    # No fade_distance/fade_power: POV-Ray point lights then do not fall off.
    return f"light_source {{ {pov_vector(position)} color rgb {pov_vector(intensity)} }}"


def object_block(reader, obj, index, material_names, scene_dir):
    path = f"objects[{index}]"
    if not isinstance(obj, dict):
        reader.fail(path, f"expected an object, got {obj!r}")
    material = obj.get("material")
    if material not in material_names:
        reader.fail(f"{path}.material", f"unknown material {material!r}")
    texture = f"texture {{ material_{material} }}"
    kind = obj.get("type")
    if kind == "sphere":
        center = reader.vector(obj, "center", path)
        radius = reader.number(obj, "radius", path)
        if radius <= 0.0:
            reader.fail(f"{path}.radius", f"must be positive, got {radius}")
        return f"sphere {{ {pov_vector(center)}, {pov_number(radius)} {texture} }}"
    if kind == "triangle":
        vertices = obj.get("vertices")
        if not isinstance(vertices, list) or len(vertices) != 3:
            reader.fail(f"{path}.vertices", "expected 3 vertices")
        points = [reader.vector({"v": v}, "v", f"{path}.vertices[{k}]") for k, v in enumerate(vertices)]
        return "triangle { " + ", ".join(pov_vector(p) for p in points) + f" {texture} }}"
    if kind == "cylinder":
        base = reader.vector(obj, "base", path)
        top = reader.vector(obj, "top", path)
        radius = reader.number(obj, "radius", path)
        caps = obj.get("caps", True)
        if not isinstance(caps, bool):
            reader.fail(f"{path}.caps", f"expected true or false, got {caps!r}")
        if radius <= 0.0 or base == top:
            reader.fail(path, "needs a positive radius and base != top")
        open_keyword = "" if caps else " open"
        return (f"cylinder {{ {pov_vector(base)}, {pov_vector(top)}, {pov_number(radius)}"
                f"{open_keyword} {texture} }}")
    if kind == "mesh":
        return mesh_block(reader, obj, path, texture, scene_dir)
    reader.fail(f"{path}.type", f"unknown object type {kind!r}")


# ---------------------------------------------------------------- meshes

def mesh_placement(reader, obj, path):
    """(place_point, place_normal): our mesh transform, scale, then rotations about x, y, z, then translate.

    Rotations are right-handed, in degrees (glm::rotate, as in
    host/scene/mesh_loader.cpp). Normals take the inverse transpose of the
    linear part, which for R * S is R * S^-1: divide by the scale, rotate,
    normalize.
    """
    if isinstance(obj.get("scale"), list):
        scale = reader.vector(obj, "scale", path)
    else:
        scale = [reader.number(obj, "scale", path, 1)] * 3
    if min(scale) <= 0.0:
        reader.fail(f"{path}.scale", f"must be positive, got {obj.get('scale')!r}")
    rotate_deg = reader.vector(obj, "rotate_deg", path, [0, 0, 0])
    translate = reader.vector(obj, "translate", path, [0, 0, 0])
    sines_cosines = [(math.sin(math.radians(a)), math.cos(math.radians(a))) for a in rotate_deg]

    def rotate(v):
        x, y, z = v
        (sx, cx), (sy, cy), (sz, cz) = sines_cosines
        y, z = y * cx - z * sx, y * sx + z * cx
        x, z = x * cy + z * sy, -x * sy + z * cy
        x, y = x * cz - y * sz, x * sz + y * cz
        return [x, y, z]

    def place_point(p):
        return [c + t for c, t in zip(rotate([c * s for c, s in zip(p, scale)]), translate)]

    def place_normal(n):
        return normalize(rotate([c / s for c, s in zip(n, scale)]))

    return place_point, place_normal


def mesh_block(reader, obj, path, texture, scene_dir):
    """A POV-Ray mesh2 for one mesh object; with "smooth", its vertex normals as normal_vectors.

    POV-Ray interpolates normal_vectors by barycentric weight and normalizes,
    as our kernel does; both then turn the normal towards the viewer.
    """
    file_name = obj.get("file")
    if not isinstance(file_name, str) or not file_name:
        reader.fail(f"{path}.file", f"expected a file name, got {file_name!r}")
    smooth = obj.get("smooth", False)
    if not isinstance(smooth, bool):
        reader.fail(f"{path}.smooth", f"expected true or false, got {smooth!r}")
    file_materials = obj.get("file_materials", False)
    if not isinstance(file_materials, bool):
        reader.fail(f"{path}.file_materials", f"expected true or false, got {file_materials!r}")
    place_point, place_normal = mesh_placement(reader, obj, path)
    mesh_path = os.path.join(scene_dir, file_name)
    declarations, textures, triangle_textures = [], [texture], None
    try:
        if file_name.lower().endswith(".ply"):
            positions, normals, triangles = read_ply(mesh_path, file_name)
        else:
            positions, normals, triangles, triangle_materials, mtl_files = read_obj_with_materials(mesh_path,
                                                                                                   file_name)
            if file_materials:
                # Each .mtl material a texture of its own; faces without one take the object's (index 0).
                found = {}
                for mtl in mtl_files:
                    found.update(read_mtl(os.path.join(os.path.dirname(mesh_path), mtl), mtl))
                index = {}
                for name in dict.fromkeys(m for m in triangle_materials if m is not None):
                    if name not in found:
                        reader.fail(f"{path}.file", f"{file_name}: usemtl {name!r} names no material of its .mtl")
                    declared = f"{path}_{name}".translate({ord(c): "_" for c in "[].-:/ "})
                    declarations.append(texture_block(reader, declared, found[name]))
                    index[name] = len(textures)
                    textures.append(f"texture {{ material_{declared} }}")
                triangle_textures = [index.get(m, 0) for m in triangle_materials]
    except ObjError as error:
        reader.fail(f"{path}.file", str(error))
    parts = ["mesh2 {",
             f"  vertex_vectors {{ {len(positions)},",
             ",\n".join("    " + pov_vector(place_point(p)) for p in positions),
             "  }"]
    if smooth:
        for k, triangle in enumerate(triangles):
            if any(vn is None for _, vn in triangle):
                reader.fail(f"{path}.smooth", f"{file_name}: \"smooth\": true needs a vertex normal (vn) at "
                            f"every corner; face {k + 1} lacks one")
        parts += [f"  normal_vectors {{ {len(normals)},",
                  ",\n".join("    " + pov_vector(place_normal(n)) for n in normals),
                  "  }"]
    if triangle_textures is not None:
        parts += [f"  texture_list {{ {len(textures)},", ",\n".join("    " + t for t in textures), "  }"]
    parts += [f"  face_indices {{ {len(triangles)},",
              ",\n".join("    <{}, {}, {}>".format(*(v for v, _ in t)) +
                          ("" if triangle_textures is None else f", {triangle_textures[k]}")
                          for k, t in enumerate(triangles)),
              "  }"]
    if smooth:
        parts += [f"  normal_indices {{ {len(triangles)},",
                  ",\n".join("    <{}, {}, {}>".format(*(vn for _, vn in t)) for t in triangles),
                  "  }"]
    parts += [f"  {texture}", "}"]
    return "\n".join(declarations + parts)


def render_settings(reader, scene, width=None, height=None, max_depth=None):
    """(width, height, max_depth) from the scene's render block, with command-line overrides."""
    render = reader.table(scene, "render", "", {})
    width = width if width is not None else reader.number(render, "width", "render", 640)
    height = height if height is not None else reader.number(render, "height", "render", 480)
    max_depth = max_depth if max_depth is not None else reader.number(render, "max_depth", "render", 5)
    for key, value, smallest in (("width", width, 1), ("height", height, 1), ("max_depth", max_depth, 0)):
        if value != int(value) or value < smallest:
            reader.fail(f"render.{key}", f"expected an integer >= {smallest}, got {value}")
    if max_depth + 1 > POVRAY_MAX_TRACE_LEVEL:
        reader.fail("render.max_depth", f"POV-Ray allows at most {POVRAY_MAX_TRACE_LEVEL - 1} bounces")
    return int(width), int(height), int(max_depth)


def scene_to_pov(scene, source="<scene>", width=None, height=None, max_depth=None, scene_dir=None):
    """POV-Ray 3.7 SDL text for a parsed scene JSON; overrides replace the render block's values.

    Mesh files are read relative to scene_dir (default: the directory of source).
    """
    reader = SceneReader(source)
    scene_dir = os.path.dirname(source) if scene_dir is None else scene_dir
    if not isinstance(scene, dict) or scene.get("version") != 1:
        reader.fail("version", "expected scene format version 1")
    width, height, max_depth = render_settings(reader, scene, width, height, max_depth)
    render = reader.table(scene, "render", "", {})
    background = reader.vector(render, "background", "render", [0, 0, 0])
    ambient_light = reader.vector(render, "ambient", "render", [1, 1, 1])
    materials = reader.table(scene, "materials", "", {})

    parts = [
        f"// Generated by tools/scene2pov.py from {source}; render at {width}x{height} with:",
        "// " + shlex.join(povray_command("SCENE.pov", "SCENE.png", width, height)),
        "#version 3.7;",
        f"#if (image_width != {width} | image_height != {height})",
        f'  #error "This export matches our renderer only at {width}x{height} (+W{width} +H{height})."',
        "#end",
        "global_settings {",
        "  assumed_gamma 1.0",
        f"  ambient_light rgb {pov_vector(ambient_light)}",
        "  adc_bailout 0",
        f"  max_trace_level {max_depth + 1}",
        "}",
        f"background {{ color rgb {pov_vector(background)} }}",
        camera_block(reader, reader.table(scene, "camera", ""), width, height),
    ]
    for name, material in materials.items():
        if not isinstance(material, dict):
            reader.fail(f"materials.{name}", f"expected an object, got {material!r}")
        if not name.isidentifier() or not name.isascii():
            reader.fail(f"materials.{name}", "material names must be ASCII identifiers")
        parts.append(texture_block(reader, name, material))
    parts += [light_block(reader, light, k) for k, light in enumerate(reader.array(scene, "lights", ""))]
    parts += [object_block(reader, obj, k, materials, scene_dir)
              for k, obj in enumerate(reader.array(scene, "objects", ""))]
    return "\n".join(parts) + "\n"


def export_scene_file(scene_path, pov_path, width=None, height=None, max_depth=None):
    """Write POV-Ray SDL for the scene file at scene_path; returns (width, height) it renders at.

    Raises SceneError naming the file for unreadable input, a scene that
    cannot be exported or an output that cannot be written.
    """
    try:
        with open(scene_path, encoding="utf-8") as f:
            scene = json.load(f)
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as error:
        raise SceneError(f"{scene_path}: {error}") from None
    pov = scene_to_pov(scene, scene_path, width, height, max_depth)
    width, height, _ = render_settings(SceneReader(scene_path), scene, width, height, max_depth)
    try:
        with open(pov_path, "w", encoding="utf-8") as f:
            f.write(pov)
    except OSError as error:
        raise SceneError(f"{pov_path}: {error}") from None
    return width, height


def povray_command(pov_path, png_path, width, height, threads=None):
    """argv that renders an export exactly as scene2pov intends.

    -A: one ray through each pixel centre, like our renderer. File_Gamma=sRGB
    (with the export's assumed_gamma 1.0): 8-bit piecewise sRGB, rounded.
    Dither=off and -UA keep pixels a pure function of the traced colour.
    """
    threads = threads or os.cpu_count() or 1
    return ["povray", f"+I{pov_path}", f"+O{png_path}", f"+W{width}", f"+H{height}",
            "-A", f"+WT{threads}", "-D", "-V", "+FN8", "-UA", "File_Gamma=sRGB", "Dither=off"]


def main(argv=None):
    parser = argparse.ArgumentParser(description="Export a scene JSON to POV-Ray 3.7 SDL.")
    parser.add_argument("scene", help="scene JSON file (version 1)")
    parser.add_argument("-o", "--output", required=True, help="POV-Ray scene file to write")
    parser.add_argument("--width", type=int, help="override render.width")
    parser.add_argument("--height", type=int, help="override render.height")
    parser.add_argument("--max-depth", type=int, help="override render.max_depth")
    parser.add_argument("--print-command", action="store_true",
                        help="print the povray command line that renders OUT.pov")
    parser.add_argument("--png", help="image path for --print-command (default: OUT.pov with .png)")
    parser.add_argument("--threads", type=int, help="POV-Ray worker threads (default: all CPUs)")
    args = parser.parse_args(argv)

    try:
        width, height = export_scene_file(args.scene, args.output, args.width, args.height, args.max_depth)
    except SceneError as error:
        sys.exit(str(error))
    if args.print_command:
        png = args.png or os.path.splitext(args.output)[0] + ".png"
        print(shlex.join(povray_command(args.output, png, width, height, args.threads)))


if __name__ == "__main__":
    main()
