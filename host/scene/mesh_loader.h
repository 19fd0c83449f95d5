// Triangle meshes from Wavefront OBJ files (obj_text.h; their .mtl files by
// tinyobjloader), transformed into
// world space and appended to the scene's triangles; the other formats are in
// mesh_library.h.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>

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

// The transform as a matrix, in that order.
glm::mat4 objectToWorld(const MeshTransform& t);

struct MeshOptions {
    MeshTransform transform;
    bool smooth = false;  // interpolate the OBJ's vertex normals (needs vn entries)
    uint32_t material = 0;       // every face's, or (fileMaterials) those the file leaves without one
    bool fileMaterials = false;  // "file_materials": faces take the file's materials (mtl_material.h, gltf_material.h)
};

// Loads `objPath` (shown as `objName` in messages; `where` is the JSON path of
// the object's "file" key). Throws SceneError for a missing or unreadable
// file, content of another mesh format, no faces, a non-finite coordinate or
// an index out of range, naming the OBJ file and the line where one is known.
// A missing .mtl or an undefined usemtl is a message in `warnings` (for
// `where`): the mesh takes options.material; with options.fileMaterials it
// is an error, and each .mtl material used is appended to scene.materials.
void appendObjMesh(const std::filesystem::path& objPath, const std::string& objName, const Location& where,
                   const MeshOptions& options, Scene& scene, std::vector<std::string>& warnings);

}  // namespace rt
