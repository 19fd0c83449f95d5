// Meshes in PLY, STL and glTF 2.0 (.gltf, .glb): PLY read in-process
// (ply_reader.h), the others by the mesh reader module (mesh_module.h,
// assimp); checked and placed here, in world space.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "mesh_format.h"
#include "mesh_loader.h"

namespace rt {

// Loads `path` (shown as `name`; `where` is the JSON path of the object's
// "file" key) in `format`, the one its extension names. Throws SceneError,
// naming the file, for content of another format, a NUL byte in a text
// format, a PLY that does not match its header (ply_reader.h), a buffer
// the input layer refuses, anything assimp refuses, a face naming a missing
// vertex, a non-finite coordinate, no triangles, or "smooth" without the
// file's normals. Notes what the file holds and the renderer ignores (its
// cameras, lights, points and lines) in `warnings`, as messages for `where`.
void appendLibraryMesh(const std::filesystem::path& path, MeshFormat format, const std::string& name,
                       const Location& where, const MeshOptions& options, Scene& scene,
                       std::vector<std::string>& warnings);

}  // namespace rt
