// Triangle meshes from Wavefront OBJ files (tinyobjloader), transformed into
// world space and appended to the scene's triangles.
#pragma once

#include <filesystem>
#include <string>

#include "scene.h"
#include "scene_location.h"

namespace rt {

// Applied in this order: scale, rotations about x, then y, then z (degrees),
// then translation.
struct MeshTransform {
    vec3 scale{1.0f};
    vec3 rotateDeg{0.0f};
    vec3 translate{0.0f};
};

struct MeshOptions {
    MeshTransform transform;
    bool smooth = false;  // interpolate the OBJ's vertex normals (needs vn entries)
    uint32_t material = 0;
};

// Loads `objPath` (shown as `objName` in messages; `where` is the JSON path of
// the object's "file" key). Throws SceneError for a missing or unreadable
// file, no faces, a non-finite coordinate or an index out of range, naming
// the OBJ file and the line where one is known.
void appendObjMesh(const std::filesystem::path& objPath, const std::string& objName, const Location& where,
                   const MeshOptions& options, Scene& scene);

}  // namespace rt
