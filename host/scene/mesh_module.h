// The mesh reader module (raytrace-mesh.so): STL and glTF 2.0 through
// the Open Asset Import Library, loaded with dlopen only when a scene names
// such a mesh, so that --version and every other scene pay nothing for
// assimp and its dependencies. OBJ is read in-process (obj_text.h, faster
// than either library: docs/bench/loading.md), and so is PLY (ply_reader.h).
// The module opens no file itself: the main file arrives as bytes, and every file it names (a glTF's buffers) is read
// through `readFile`, the host's input layer (size limit, refusal of devices,
// the read restriction).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "mesh_format.h"

namespace rt {

// Reads a file the mesh names, at `path` as the file writes it, resolved
// against the mesh's folder. Returns false with the reason (naming the file)
// in `error`.
using ReadMeshPartFunction = bool (*)(void* context, const std::string& path, std::string& bytes,
                                      std::string& error);

struct MeshReadRequest {
    std::string path;   // the main file as opened, for assimp's relative lookups
    std::string bytes;  // its content
    MeshFormat format;  // chosen by the extension; the content has been checked to match
    ReadMeshPartFunction readFile;
    void* readContext;
};

// A glTF 2.0 material's metallic-roughness parameters (glTF 2.0 §3.9.2), as
// the file gives them (its defaults where it gives none); gltf_material.h
// maps them onto the scene's model.
struct FileMaterialParameters {
    std::string name;
    float baseColor[4] = {1.0f, 1.0f, 1.0f, 1.0f};  // baseColorFactor, linear RGBA
    float metallic = 1.0f, roughness = 1.0f;
    float transmission = 0.0f;  // KHR_materials_transmission
    float ior = 1.5f;           // KHR_materials_ior
    bool textured = false;      // names a texture, which the renderer ignores
};

struct MeshReadResult {
    std::vector<glm::vec3> positions;  // 3 per triangle, the file's node transforms applied; or per vertex, see corners
    std::vector<glm::vec3> normals;    // as positions, likewise; empty when any mesh lacks them
    // Empty, or 3 per triangle: indices into positions and normals, which then hold one entry per vertex.
    std::vector<uint32_t> corners;
    std::string meshWithoutNormals;    // the first such mesh's name, for the "smooth" error
    std::size_t skippedPrimitives = 0;  // points and lines: no area to render
    std::size_t cameras = 0, lights = 0;  // in the file, and ignored
    std::size_t commentLikeHeaderLines = 0;  // PLY: unknown lines before the first element, read as comments
    std::size_t firstCommentLikeLine = 0;    // the first of them, 1-based
    std::vector<FileMaterialParameters> materials;  // the file's own (glTF), in file order
    std::vector<int32_t> triangleMaterial;  // per triangle, into materials; -1 where the file gives none
};

// Returns false with assimp's reason in `error`.
using ReadMeshFunction = bool (*)(const MeshReadRequest& request, MeshReadResult& result, std::string& error);

// What the module exports, by the C name kMeshModuleEntry. The version
// changes whenever a struct above or the function's signature does.
struct MeshModuleApi {
    uint32_t version;
    ReadMeshFunction read;
};
constexpr uint32_t kMeshModuleVersion = 4;
constexpr const char* kMeshModuleEntry = "raytrace_mesh_module";
constexpr const char* kMeshModuleFile = "raytrace-mesh.so";

}  // namespace rt
