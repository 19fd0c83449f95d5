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

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <tiny_obj_loader.h>

#include "input_file.h"
#include "mesh_format.h"
#include "mtl_material.h"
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

bool isObjSpace(char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

// v, vt and vn lines: the lists face indices point into.
struct ObjCounts {
    std::int64_t vertices = 0, texcoords = 0, normals = 0;
};

// A face corner's index, or the reason it is not one. OBJ indices are 1-based,
// and negative ones count back from the last element defined so far.
// tinyobjloader reads them with atoi, so 4294967299 wraps onto vertex 3:
// every index is read here first, in full, with std::from_chars.
struct ObjElement {
    std::string_view one, many;  // "vertex", "vertices"
};

// The message is built only for an index that fails: at a million faces,
// building it for each (quotedExcerpt escapes through a JSON string) cost
// more than tinyobjloader's whole parse.
std::optional<std::string> checkObjIndex(std::string_view text, std::int64_t definedSoFar, std::int64_t total,
                                         const ObjElement& what) {
    std::int64_t index = 0;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), index);
    const bool whole = !text.empty() && error != std::errc::invalid_argument && end == text.data() + text.size();
    const bool inRange = error != std::errc::result_out_of_range && index != 0 && index <= total;
    if (whole && inRange && index >= -definedSoFar) return std::nullopt;
    const std::string shown = std::string(what.one) + " index " + quotedExcerpt(text);
    auto count = [&](std::int64_t n) { return std::to_string(n) + " " + std::string(n == 1 ? what.one : what.many); };
    if (!whole) return shown + " is not a whole number";
    if (!inRange) return shown + " is out of range: the file has " + count(total) + ", numbered from 1";
    return shown + " is out of range: counting back, only " + count(definedSoFar) + " come before it";
}

// Whether an OBJ number token is a finite float: the whole token a decimal
// (std::from_chars, which allocates nothing; a leading '+' allowed, as
// tinyobjloader allows it), finite and within float range.
bool isFiniteObjNumber(std::string_view token) {
    if (token.size() > 1 && token[0] == '+' && token[1] != '-') token.remove_prefix(1);
    double value = 0;
    const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
    return error == std::errc() && end == token.data() + token.size() && std::isfinite(value) &&
           std::abs(value) <= double(std::numeric_limits<float>::max());
}

// The OBJ text, line by line, before tinyobjloader sees it, so each problem
// names its line: every number of the v and vn lines is finite (tinyobjloader
// reads "nan" and "inf" as 0 without a word), and every face has at least 3
// corners whose indices exist (and, for smooth meshes, a normal index each).
// A pointer scan, not a stream per line: at a million vertices the streams'
// locale lookups cost more than tinyobjloader's whole parse.
void checkObjText(std::string_view text, const std::string& name, const Location& where, bool smooth) {
    auto lines = [&text](auto&& visit) {
        std::size_t lineNo = 1;
        for (std::size_t start = 0; start < text.size(); ++lineNo) {
            std::size_t end = text.find('\n', start);
            if (end == std::string_view::npos) end = text.size();
            std::string_view line = text.substr(start, end - start);
            start = end + 1;
            auto nextToken = [&line] {
                std::size_t first = 0;
                while (first < line.size() && isObjSpace(line[first])) ++first;
                std::size_t last = first;
                while (last < line.size() && !isObjSpace(line[last])) ++last;
                std::string_view token = line.substr(first, last - first);
                line.remove_prefix(last);
                return token;
            };
            visit(lineNo, nextToken(), nextToken);
        }
    };
    auto fail = [&](std::size_t lineNo, const std::string& message) {
        where.fail(name + ":" + std::to_string(lineNo) + ": " + message);
    };
    ObjCounts total;
    lines([&](std::size_t, std::string_view tag, auto&&) {
        total.vertices += tag == "v";
        total.texcoords += tag == "vt";
        total.normals += tag == "vn";
    });
    ObjCounts sofar;
    lines([&](std::size_t lineNo, std::string_view tag, auto&& nextToken) {
        if (tag == "v" || tag == "vn") {
            for (std::string_view token = nextToken(); !token.empty(); token = nextToken()) {
                if (!isFiniteObjNumber(token))
                    fail(lineNo, std::string(tag == "v" ? "vertex" : "normal") + " coordinate " +
                                     quotedExcerpt(token) + " is not a finite number");
            }
            (tag == "v" ? sofar.vertices : sofar.normals) += 1;
        } else if (tag == "vt") {
            ++sofar.texcoords;
        } else if (tag == "f") {
            std::size_t corners = 0;
            for (std::string_view corner = nextToken(); !corner.empty(); corner = nextToken(), ++corners) {
                // v, v/vt, v//vn or v/vt/vn
                const std::size_t slash = corner.find('/');
                const std::size_t second = slash == std::string_view::npos ? slash : corner.find('/', slash + 1);
                auto check = [&](std::string_view index, std::int64_t definedSoFar, std::int64_t all,
                                 const ObjElement& what) {
                    if (auto problem = checkObjIndex(index, definedSoFar, all, what)) fail(lineNo, *problem);
                };
                check(corner.substr(0, slash), sofar.vertices, total.vertices, {"vertex", "vertices"});
                if (slash != std::string_view::npos) {
                    const std::string_view texcoord = corner.substr(slash + 1, second - slash - 1);
                    if (!texcoord.empty() || second == std::string_view::npos)
                        check(texcoord, sofar.texcoords, total.texcoords, {"texture coordinate", "texture coordinates"});
                }
                if (second != std::string_view::npos) {
                    check(corner.substr(second + 1), sofar.normals, total.normals, {"normal", "normals"});
                } else if (smooth) {
                    fail(lineNo, "\"smooth\": true needs a vertex normal (vn) at every corner; corner " +
                                     quotedExcerpt(corner) + " has none");
                }
            }
            if (corners < 3)
                fail(lineNo, "a face needs at least 3 corners, found " + std::to_string(corners));
        }
    });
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

// tinyobjloader reports an undefined usemtl as a warning line of this fixed
// form, among the others (out-of-range indices) that are errors here.
constexpr std::string_view kUndefinedMaterialWarning = "material [ ";

// Splits tinyobjloader's warning lines: undefined materials into `warnings`
// (once per name) unless `strict`, the first other line returned as the error.
std::string splitObjWarnings(const std::string& all, const std::string& objName, bool strict,
                             std::vector<std::string>& warnings) {
    std::set<std::string> undefined;
    std::istringstream lines(all);
    for (std::string line; std::getline(lines, line);) {
        if (line.empty()) continue;
        if (line.rfind(kUndefinedMaterialWarning, 0) != 0) return line;
        const std::string problem =
            "usemtl " +
            line.substr(kUndefinedMaterialWarning.size(), line.find(" ]") - kUndefinedMaterialWarning.size()) +
            " names no material of its .mtl";
        if (strict) return problem;
        if (undefined.insert(line).second)
            warnings.push_back(objName + ": " + problem + "; the mesh takes the scene's material");
    }
    return {};
}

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

// An istream over text already in memory, without the copy a stringbuf makes.
struct TextView final : std::streambuf {
    explicit TextView(std::string& text) { setg(text.data(), text.data(), text.data() + text.size()); }
};

}  // namespace

// Scale, then rotate about x, y, z (degrees), then translate.
glm::mat4 objectToWorld(const MeshTransform& t) {
    glm::mat4 m = glm::translate(glm::mat4(1.0f), t.translate);
    m = glm::rotate(m, glm::radians(t.rotateDeg.z), vec3(0, 0, 1));
    m = glm::rotate(m, glm::radians(t.rotateDeg.y), vec3(0, 1, 0));
    m = glm::rotate(m, glm::radians(t.rotateDeg.x), vec3(1, 0, 0));
    return glm::scale(m, t.scale);
}

void appendObjMesh(const std::filesystem::path& objPath, const std::string& objName, const Location& where,
                   const MeshOptions& options, Scene& scene, std::vector<std::string>& warnings) {
    std::string text = readMeshFile(objPath, objName, where);
    checkObjText(text, objName, where, options.smooth);

    tinyobj::attrib_t attrib;
    std::vector<tinyobj::shape_t> shapes;
    std::vector<tinyobj::material_t> materials;
    std::string objWarnings, objErrors;
    MtlThroughInputLayer mtlReader(objPath.parent_path(), objName, options.fileMaterials, warnings);
    TextView view(text);
    std::istream stream(&view);
    if (!tinyobj::LoadObj(&attrib, &shapes, &materials, &objWarnings, &objErrors, &stream, &mtlReader,
                          /*triangulate=*/true, /*default_vcols_fallback=*/false))
        where.fail(objName + ": " + firstLine(objErrors));
    // Its warnings include out-of-range face indices, which it otherwise
    // reports as success: every warning but an undefined material is an error.
    if (!mtlReader.error().empty()) where.fail(mtlReader.error());
    if (const std::string error = splitObjWarnings(objWarnings, objName, options.fileMaterials, warnings);
        !error.empty())
        where.fail(objName + ": " + error);
    const std::vector<uint32_t> fileMaterial =
        options.fileMaterials ? appendFileMaterials(materials, objName, where, scene, warnings) : std::vector<uint32_t>{};

    const size_t vertexCount = attrib.vertices.size() / 3;
    const size_t normalCount = attrib.normals.size() / 3;
    const glm::mat4 toWorld = objectToWorld(options.transform);
    const glm::mat3 normalToWorld = glm::transpose(glm::inverse(glm::mat3(toWorld)));
    auto position = [&](int index) {
        const float* v = &attrib.vertices[3 * size_t(index)];
        return vec3(toWorld * glm::vec4(v[0], v[1], v[2], 1.0f));
    };
    auto normal = [&](int index) {
        const float* n = &attrib.normals[3 * size_t(index)];
        return glm::normalize(normalToWorld * vec3(n[0], n[1], n[2]));
    };

    size_t faces = 0;
    // checkObjText proved every index; these checks keep the reads below in bounds
    // should tinyobjloader ever split a line differently.
    for (const tinyobj::shape_t& shape : shapes) {
        const std::vector<tinyobj::index_t>& indices = shape.mesh.indices;
        for (size_t f = 0; f + 2 < indices.size(); f += 3, ++faces) {
            const tinyobj::index_t* idx = &indices[f];
            for (int k = 0; k < 3; ++k)
                if (idx[k].vertex_index < 0 || size_t(idx[k].vertex_index) >= vertexCount)
                    where.fail(objName + ": face " + std::to_string(faces + 1) + " of shape \"" + shape.name +
                               "\" refers to a vertex that does not exist (" + std::to_string(vertexCount) +
                               " vertices)");
            Triangle tri;
            tri.v0 = position(idx[0].vertex_index);
            tri.v1 = position(idx[1].vertex_index);
            tri.v2 = position(idx[2].vertex_index);
            const int fileId = options.fileMaterials ? shape.mesh.material_ids[f / 3] : -1;
            tri.material = fileId >= 0 && size_t(fileId) < fileMaterial.size() ? fileMaterial[size_t(fileId)]
                                                                               : options.material;
            if (options.smooth) {
                for (int k = 0; k < 3; ++k)
                    if (idx[k].normal_index < 0 || size_t(idx[k].normal_index) >= normalCount)
                        where.fail(objName + ": \"smooth\": true needs a vertex normal (vn) at every corner; face " +
                                   std::to_string(faces + 1) + " of shape \"" + shape.name + "\" lacks one");
                tri.normals = int32_t(scene.vertexNormals.size());
                scene.vertexNormals.push_back(
                    {normal(idx[0].normal_index), normal(idx[1].normal_index), normal(idx[2].normal_index)});
            }
            scene.triangles.push_back(tri);
        }
    }
    if (faces == 0) where.fail(objName + ": the mesh has no faces");
}

}  // namespace rt
