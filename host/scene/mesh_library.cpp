#include "mesh_library.h"

#include <cmath>
#include <cstring>
#include <limits>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>

#include "gltf_material.h"
#include "input_file.h"
#include "mesh_module.h"
#include "module_file.h"
#include "ply_reader.h"
#include "scene_loader.h"
#include "text_position.h"

namespace rt {
namespace {

constexpr InputKind kLibraryMeshInput{"mesh file", "a mesh file (.ply, .stl, .gltf or .glb)", true};
constexpr InputKind kMeshPartInput{"file", "a file the mesh names (a glTF buffer)", true};

// Loaded once, on the first such mesh; a process that never reads one never
// maps assimp. Missing or broken, it is a fault of the installation, not of
// the scene (exit 1).
const MeshModuleApi& meshModule(const Location& where, const std::string& name) {
    static const OpenedModule opened = openModule(kMeshModuleFile, "mesh reader module", kMeshModuleEntry,
                                                  kMeshModuleVersion);
    const auto* api = static_cast<const MeshModuleApi*>(opened.api);
    if (api == nullptr || api->read == nullptr)
        throw FailureError(where.describe(name + ": cannot read it: " +
                                          (api ? "the mesh reader module has no reader" : opened.error)));
    return *api;
}

struct PartContext {
    const Location& where;
    const std::string& name;
    std::string refusal;  // the input layer's first, whole message
};

// The module's every read of another file, through the input layer.
bool readMeshPart(void* context, const std::string& path, std::string& bytes, std::string& error) {
    auto& part = *static_cast<PartContext*>(context);
    try {
        bytes = readBinaryInput(path, kMeshPartInput, part.where.describe(part.name + ": " + path));
        return true;
    } catch (const SceneError& refused) {
        error = refused.what();
        if (part.refusal.empty()) part.refusal = error;
        return false;
    }
}

void requireContentMatches(std::string_view bytes, MeshFormat format, const std::string& name, const Location& where) {
    const std::optional<MeshFormat> content = meshFormatOfContent(bytes);
    if (content == format) return;
    const std::string expected = describeMeshFormat(format);
    if (content) where.fail(name + ": the content is " + describeMeshFormat(*content) + ", not " + expected + " as its extension says");
    std::string why = "not " + expected;
    if (format == MeshFormat::Stl && bytes.size() >= 84)
        why += ": neither ASCII (\"solid ... facet\") nor binary (84 + 50 bytes per facet; the count at byte 80 "
               "does not match the file's " + std::to_string(bytes.size()) + " bytes)";
    where.fail(name + ": " + why);
}

// Every coordinate a triangle's corner uses is a finite number; the message
// names the first triangle that uses one that is not. `corners` as in
// MeshReadResult: empty when `values` holds 3 entries per triangle.
void requireFinite(const std::vector<vec3>& values, const std::vector<uint32_t>& corners, const char* what,
                   const std::string& name, const Location& where) {
    auto finite = [](const vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); };
    std::size_t firstBad = values.size();
    for (std::size_t i = 0; i < values.size() && firstBad == values.size(); ++i)
        if (!finite(values[i])) firstBad = i;
    if (firstBad == values.size()) return;
    std::size_t corner = firstBad;  // one entry per corner
    if (!corners.empty()) {
        corner = corners.size();
        for (std::size_t c = 0; c < corners.size() && corner == corners.size(); ++c)
            if (!finite(values[corners[c]])) corner = c;
        if (corner == corners.size()) return;  // no triangle uses it
    }
    where.fail(name + ": triangle " + std::to_string(corner / 3 + 1) + " has a " + what +
               " coordinate that is not a finite number");
}

}  // namespace

void appendLibraryMesh(const std::filesystem::path& path, MeshFormat format, const std::string& name,
                       const Location& where, const MeshOptions& options, Scene& scene,
                       std::vector<std::string>& warnings) {
    MeshReadRequest request;
    request.path = path.string();
    request.bytes = readBinaryInput(path, kLibraryMeshInput, where.describe(name));
    request.format = format;
    requireContentMatches(request.bytes, format, name, where);
    if (isTextMesh(format, request.bytes)) {
        if (const void* nul = std::memchr(request.bytes.data(), '\0', request.bytes.size()))
            where.fail(name + ":" +
                       std::to_string(
                           positionOfByte(request.bytes, std::size_t(static_cast<const char*>(nul) - request.bytes.data()))
                               .line) +
                       ": NUL byte; " + describeMeshFormat(format) + " of this kind is text");
    }
    MeshReadResult read;
    if (format == MeshFormat::Ply) {
        read = readPly(request.bytes, name, where);
    } else {
        PartContext context{where, name, {}};
        request.readFile = readMeshPart;
        request.readContext = &context;
        std::string error;
        if (!meshModule(where, name).read(request, read, error)) {
            if (!context.refusal.empty()) throw SceneError(context.refusal);  // names the file and its place
            where.fail(name + ": " + error);
        }
    }
    requireFinite(read.positions, read.corners, "vertex", name, where);
    requireFinite(read.normals, read.corners, "normal", name, where);
    const bool indexed = !read.corners.empty();
    const std::size_t corners = indexed ? read.corners.size() : read.positions.size();
    if (corners == 0) where.fail(name + ": the mesh has no triangles");
    if (options.smooth && read.normals.empty())
        where.fail(name + ": \"smooth\": true needs the file's vertex normals; " + read.meshWithoutNormals +
                   " has none");

    // The file's materials, appended to the scene, by their index in read.materials.
    std::vector<uint32_t> fileMaterial;
    if (options.fileMaterials) {
        bool textured = false;
        for (const FileMaterialParameters& source : read.materials) {
            std::string problem;
            Material material = materialFromGltf(source, name, problem);
            if (!problem.empty()) where.fail(name + ": material \"" + source.name + "\": " + problem);
            textured |= source.textured;
            fileMaterial.push_back(uint32_t(scene.materials.size()));
            scene.materials.push_back(std::move(material));
        }
        if (textured) warnings.push_back(name + ": its materials name textures, which are ignored");
    }
    const glm::mat4 toWorld = objectToWorld(options.transform);
    const glm::mat3 normalToWorld = glm::transpose(glm::inverse(glm::mat3(toWorld)));
    // Into the world in place: once per vertex of an indexed mesh, once per corner otherwise.
    for (vec3& p : read.positions) p = vec3(toWorld * glm::vec4(p, 1.0f));
    if (options.smooth)
        for (vec3& n : read.normals) n = glm::normalize(normalToWorld * n);
    auto vertexOf = [&](std::size_t corner) -> std::size_t { return indexed ? read.corners[corner] : corner; };
    auto position = [&](std::size_t corner) { return read.positions[vertexOf(corner)]; };
    auto normal = [&](std::size_t corner) { return read.normals[vertexOf(corner)]; };
    scene.triangles.reserve(scene.triangles.size() + corners / 3);
    for (std::size_t i = 0; i + 2 < corners; i += 3) {
        Triangle tri;
        tri.v0 = position(i);
        tri.v1 = position(i + 1);
        tri.v2 = position(i + 2);
        const std::size_t t = i / 3;
        const int32_t fileId = t < read.triangleMaterial.size() ? read.triangleMaterial[t] : -1;
        tri.material = fileId >= 0 && std::size_t(fileId) < fileMaterial.size() ? fileMaterial[std::size_t(fileId)]
                                                                                : options.material;
        if (options.smooth) {
            tri.normals = int32_t(scene.vertexNormals.size());
            scene.vertexNormals.push_back({normal(i), normal(i + 1), normal(i + 2)});
        }
        scene.triangles.push_back(tri);
    }
    if (read.skippedPrimitives)
        warnings.push_back(name + ": " + std::to_string(read.skippedPrimitives) +
                           " point(s) and line(s) have no area and are ignored");
    if (read.commentLikeHeaderLines)
        warnings.push_back(name + ":" + std::to_string(read.firstCommentLikeLine) + ": " +
                           std::to_string(read.commentLikeHeaderLines) +
                           " header line(s) before the first element start with no PLY keyword; read as comments");
    if (read.cameras || read.lights)
        warnings.push_back(name + ": its " + std::to_string(read.cameras) + " camera(s) and " +
                           std::to_string(read.lights) + " light(s) are ignored; the scene's own are used");
}

}  // namespace rt
