#include "mesh_loader.h"

#include <cerrno>
#include <charconv>
#include <cstdint>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <optional>
#include <set>
#include <sstream>
#include <string_view>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <tiny_obj_loader.h>

#include "input_file.h"
#include "mesh_format.h"
#include "mtl_material.h"
#include "obj_text.h"
#include "scene_loader.h"
#include "text_position.h"

namespace rt {
namespace {

constexpr InputKind kMeshInput{"mesh file", "an .obj file", true};
constexpr InputKind kMtlInput{"material file", "an .mtl file", true};

std::string readMeshFile(const std::filesystem::path& path, const std::string& name, const Location& where) {
    TextInput input = readTextInput(path, kMeshInput, where.describe(name));
    // Before the NUL rule: a binary PLY, STL or glb misnamed .obj has NUL bytes.
    if (const std::optional<MeshFormat> content = meshFormatOfContent(input.text))
        where.fail(name + ": the content is " + describeMeshFormat(*content) + ", not " +
                   describeMeshFormat(MeshFormat::Obj) + " as its extension says");
    if (input.nulByte) {
        where.fail(name + ":" + std::to_string(positionOfByte(input.text, *input.nulByte).line) +
                   ": NUL byte; an OBJ file is text");
    }
    return std::move(input.text);
}

std::string firstLine(const std::string& s) {
    std::string line = s.substr(0, s.find('\n'));
    return line.empty() ? s : line;
}

// The .mtl files an OBJ names (mtllib), read through the input layer from the
// OBJ's folder. Where the mesh takes the scene's material, a missing, refused
// or odd .mtl is a warning; where it takes the file's (`strict`), the first
// such is error().
class MtlThroughInputLayer final : public tinyobj::MaterialReader {
public:
    MtlThroughInputLayer(std::filesystem::path folder, const std::string& objName, bool strict,
                         std::vector<std::string>& warnings)
        : folder_(std::move(folder)), objName_(objName), strict_(strict), warnings_(warnings) {}

    const std::string& error() const { return error_; }

    bool operator()(const std::string& file, std::vector<tinyobj::material_t>* materials,
                    std::map<std::string, int>* names, std::string*, std::string*) override {
        const std::string shownAs = objName_ + ": mtllib " + file;
        try {
            TextInput input = readTextInput(folder_ / file, kMtlInput, shownAs);
            if (input.nulByte) {
                report(shownAs + ":" + std::to_string(positionOfByte(input.text, *input.nulByte).line) +
                       ": NUL byte; an .mtl file is text");
                return true;
            }
            std::istringstream stream(std::move(input.text));
            std::string mtlWarnings, mtlErrors;
            tinyobj::LoadMtl(names, materials, &stream, &mtlWarnings, &mtlErrors);
            if (!mtlWarnings.empty()) warnings_.push_back(shownAs + ": " + firstLine(mtlWarnings));
        } catch (const SceneError& refused) {
            report(refused.what());
        }
        return true;  // else tinyobjloader adds a warning of its own
    }

private:
    void report(const std::string& problem) {
        if (!strict_) warnings_.push_back(problem + "; the mesh takes the scene's material");
        else if (error_.empty()) error_ = problem;
    }

    std::filesystem::path folder_;
    const std::string& objName_;
    bool strict_;
    std::vector<std::string>& warnings_;
    std::string error_;
};

// Appends the .mtl materials to the scene; returns their scene indices, by
// tinyobjloader's material id.
std::vector<uint32_t> appendFileMaterials(const std::vector<tinyobj::material_t>& materials, const std::string& objName,
                                          const Location& where, Scene& scene, std::vector<std::string>& warnings) {
    std::vector<uint32_t> index;
    bool maps = false;
    for (const tinyobj::material_t& source : materials) {
        std::string problem;
        Material material = materialFromMtl(source, objName, problem);
        if (!problem.empty()) where.fail(objName + ": material \"" + source.name + "\" of its .mtl: " + problem);
        maps |= mtlHasTextureMaps(source);
        index.push_back(uint32_t(scene.materials.size()));
        scene.materials.push_back(std::move(material));
    }
    if (maps) warnings.push_back(objName + ": its .mtl names texture maps (map_*), which are ignored");
    return index;
}

}  // namespace

// Scale, then rotate about x, y, z (degrees), then translate.
glm::mat4 objectToWorld(const MeshTransform& t) {
    glm::mat4 m = glm::translate(glm::mat4(1.0f), t.translate);
    m = glm::rotate(m, glm::radians(t.rotateDeg.z), vec3(0, 0, 1));
    m = glm::rotate(m, glm::radians(t.rotateDeg.y), vec3(0, 1, 0));
    m = glm::rotate(m, glm::radians(t.rotateDeg.x), vec3(1, 0, 0));
    return glm::scale(m, t.scale);
}

// An mtllib line's file names: separated by spaces, "\ " a space inside one.
std::vector<std::string> mtlFileNames(std::string_view line) {
    std::vector<std::string> names(1);
    for (std::size_t i = 0; i < line.size(); ++i) {
        if (line[i] == '\\' && i + 1 < line.size() && line[i + 1] == ' ') names.back() += line[++i];
        else if (line[i] == ' ' || line[i] == '\t') { if (!names.back().empty()) names.emplace_back(); }
        else names.back() += line[i];
    }
    if (names.back().empty()) names.pop_back();
    return names;
}

void appendObjMesh(const std::filesystem::path& objPath, const std::string& objName, const Location& where,
                   const MeshOptions& options, Scene& scene, std::vector<std::string>& warnings) {
    const std::string text = readMeshFile(objPath, objName, where);

    std::vector<tinyobj::material_t> materials;
    std::map<std::string, int> materialIds;
    std::set<std::string> loaded, undefined;
    std::string firstUndefined;
    MtlThroughInputLayer mtlReader(objPath.parent_path(), objName, options.fileMaterials, warnings);
    ObjMaterialHooks hooks;
    // As tinyobjloader read an mtllib line: the first of its files not read before.
    hooks.library = [&](std::string_view line) {
        for (const std::string& file : mtlFileNames(line)) {
            if (!loaded.insert(file).second) continue;
            mtlReader(file, &materials, &materialIds, nullptr, nullptr);
            break;
        }
    };
    hooks.use = [&](std::string_view name) -> int32_t {
        const auto found = materialIds.find(std::string(name));
        if (found != materialIds.end()) return found->second;
        if (undefined.insert(std::string(name)).second) {
            const std::string problem = "usemtl '" + std::string(name) + "' names no material of its .mtl";
            if (firstUndefined.empty()) firstUndefined = problem;
            if (!options.fileMaterials) warnings.push_back(objName + ": " + problem + "; the mesh takes the scene's material");
        }
        return -1;
    };
    const ObjText obj = parseObjText(text, objName, where, options.smooth, hooks);
    if (!mtlReader.error().empty()) where.fail(mtlReader.error());
    if (options.fileMaterials && !firstUndefined.empty()) where.fail(objName + ": " + firstUndefined);
    const std::vector<uint32_t> fileMaterial =
        options.fileMaterials ? appendFileMaterials(materials, objName, where, scene, warnings) : std::vector<uint32_t>{};
    if (obj.corners.empty()) where.fail(objName + ": the mesh has no faces");

    const glm::mat4 toWorld = objectToWorld(options.transform);
    const glm::mat3 normalToWorld = glm::transpose(glm::inverse(glm::mat3(toWorld)));
    // Each vertex moved into the world once (a height field's vertex has 6 corners).
    std::vector<vec3> world(obj.vertices.size() / 3);
    for (std::size_t i = 0; i < world.size(); ++i) {
        const float* v = &obj.vertices[3 * i];
        world[i] = vec3(toWorld * glm::vec4(v[0], v[1], v[2], 1.0f));
    }
    auto position = [&](ObjCorner c) { return world[c.vertex]; };
    auto normal = [&](ObjCorner c) {
        const float* n = &obj.normals[3 * std::size_t(c.normal)];
        return glm::normalize(normalToWorld * vec3(n[0], n[1], n[2]));
    };
    const std::size_t triangles = obj.corners.size() / 3;
    scene.triangles.reserve(scene.triangles.size() + triangles);
    if (options.smooth) scene.vertexNormals.reserve(scene.vertexNormals.size() + triangles);
    for (std::size_t t = 0; t < triangles; ++t) {
        const ObjCorner* c = &obj.corners[3 * t];
        Triangle tri;
        tri.v0 = position(c[0]);
        tri.v1 = position(c[1]);
        tri.v2 = position(c[2]);
        const int32_t fileId = obj.material[t];
        tri.material = fileId >= 0 && std::size_t(fileId) < fileMaterial.size() ? fileMaterial[std::size_t(fileId)]
                                                                                : options.material;
        if (options.smooth) {  // parseObjText proved every corner has a normal
            tri.normals = int32_t(scene.vertexNormals.size());
            scene.vertexNormals.push_back({normal(c[0]), normal(c[1]), normal(c[2])});
        }
        scene.triangles.push_back(tri);
    }
}

}  // namespace rt
