// objects: the geometry. Each entry is dispatched on its "type" to one parser
// below; a new kind (e.g. "mesh") is one parser plus one row in kObjectKinds.
#include <climits>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string_view>
#include <unordered_map>
#include <utility>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "json_reader.h"
#include "mesh_library.h"
#include "mesh_loader.h"
#include "plain_object_text.h"
#include "scene_sections.h"
#include "duplicate_spheres.h"
#include "zero_area.h"

namespace rt {

struct ObjectParser::Context {
    Scene& scene;
    const std::filesystem::path& baseDir;  // mesh files are relative to the scene file
    // Transparent, so the fast path looks a name up without making a std::string.
    struct NameHash {
        using is_transparent = void;
        std::size_t operator()(std::string_view name) const { return std::hash<std::string_view>{}(name); }
    };
    std::unordered_map<std::string, uint32_t, NameHash, std::equal_to<>> materialIndex;
    Location section;                      // where "objects" is
    std::size_t entry = 0;                 // index in "objects" of the entry being parsed
    std::vector<uint32_t> sphereEntries;   // "objects" index of each sphere, for the duplicate check
    // Warnings so far, by entry; finish() merges the duplicate-sphere warnings in.
    std::vector<std::pair<std::size_t, std::string>> warnings;

    // The material appendPlain found last, by its name's text: entries tend to
    // repeat one, and comparing a few bytes costs less than hashing them.
    std::string_view lastMaterialName;
    uint32_t lastMaterial = UINT32_MAX;

    void warn(const Location& where, std::string_view message) { warnings.emplace_back(entry, where.describe(message)); }
};

namespace {

using ObjectContext = ObjectParser::Context;

uint32_t readMaterialIndex(const ObjectReader& reader, const ObjectContext& context) {
    const std::string name = readString(reader.require("material"), reader.at("material"));
    const auto found = context.materialIndex.find(name);
    if (found != context.materialIndex.end()) return found->second;
    std::vector<std::string> defined;
    for (const Material& material : context.scene.materials) defined.push_back(material.name);
    const std::string quoted = quotedExcerpt(name);
    if (defined.empty()) {
        reader.at("material")
            .fail("undefined material " + quoted + "; no materials are defined (add them under \"materials\")");
    }
    reader.at("material").fail("undefined material " + quoted + "; defined materials: " + quotedList(defined));
}

void requirePositive(const ObjectReader& reader, std::string_view key, float value) {
    if (!(value > 0.0f)) reader.at(key).fail("expected a number > 0, found " + reader.require(key).dump());
}

// type "sphere": center, radius (> 0), material.
void parseSphere(const Json& entry, const Location& where, ObjectContext& context) {
    const ObjectReader reader(entry, where, {"type", "center", "radius", "material"});
    Sphere sphere;
    reader.readRequired("center", sphere.center);
    reader.readRequired("radius", sphere.radius);
    requirePositive(reader, "radius", sphere.radius);
    sphere.material = readMaterialIndex(reader, context);

    context.scene.spheres.push_back(sphere);
    context.sphereEntries.push_back(uint32_t(context.entry));
}

// type "triangle": vertices [v0, v1, v2] (each [x, y, z]), material.
void parseTriangle(const Json& entry, const Location& where, ObjectContext& context) {
    const ObjectReader reader(entry, where, {"type", "vertices", "material"});
    const Json& vertices = reader.require("vertices");
    const Location at = reader.at("vertices");
    if (!vertices.is_array() || vertices.size() != 3) {
        at.fail("expected an array of 3 vertices, each [x, y, z], found " + describeValue(vertices));
    }
    Triangle triangle;
    triangle.v0 = readVec3(vertices[0], at.index(0));
    triangle.v1 = readVec3(vertices[1], at.index(1));
    triangle.v2 = readVec3(vertices[2], at.index(2));
    triangle.material = readMaterialIndex(reader, context);

    // In double the edge cross product of float vertices is zero only for
    // (numerically) collinear vertices, not because a tiny area underflowed.
    if (zeroAreaInFloat64(triangle)) {
        context.warn(where, "triangle has zero area (its vertices are collinear or repeated); it is kept");
    }
    context.scene.triangles.push_back(triangle);
}

// type "cylinder": base, top (axis end points), radius (> 0), caps (closed
// ends, default true), material.
void parseCylinder(const Json& entry, const Location& where, ObjectContext& context) {
    const ObjectReader reader(entry, where, {"type", "base", "top", "radius", "caps", "material"});
    Cylinder cylinder;
    reader.readRequired("base", cylinder.base);
    reader.readRequired("top", cylinder.top);
    reader.readRequired("radius", cylinder.radius);
    requirePositive(reader, "radius", cylinder.radius);
    reader.read("caps", cylinder.caps);
    cylinder.material = readMaterialIndex(reader, context);

    if (cylinder.base == cylinder.top) {
        context.warn(where, "cylinder has zero length (base equals top); it is kept");
    }
    context.scene.cylinders.push_back(cylinder);
}

// type "mesh": file (relative to the scene file; its extension chooses the
// reader: .obj in-process, .ply/.stl/.gltf/.glb in mesh_library), material, and optional
// scale (number or [sx, sy, sz], each > 0), rotate_deg [rx, ry, rz] (applied
// about x, then y, then z), translate [x, y, z], smooth (interpolate the
// file's vertex normals; default false = geometric normals), file_materials
// (OBJ and glTF: faces take the file's materials, mtl_material.h and
// gltf_material.h; "material" covers faces without one).
void parseMesh(const Json& entry, const Location& where, ObjectContext& context) {
    const ObjectReader reader(entry, where,
                              {"type", "file", "material", "file_materials", "scale", "rotate_deg", "translate", "smooth"});
    const std::string file = readString(reader.require("file"), reader.at("file"));
    if (file.empty()) reader.at("file").fail("empty path; expected the path of an .obj file");
    if (file.size() > PATH_MAX)
        reader.at("file").fail("path " + quotedExcerpt(file) + " is longer than the system allows");
    MeshOptions options;
    options.material = readMaterialIndex(reader, context);
    if (const Json* scale = reader.find("scale")) {
        if (scale->is_number()) {
            float uniform = readFloat(*scale, reader.at("scale"));
            options.transform.scale = vec3(uniform);
        } else {
            options.transform.scale = readVec3(*scale, reader.at("scale"));
        }
        const vec3 s = options.transform.scale;
        if (!(s.x > 0.0f && s.y > 0.0f && s.z > 0.0f))
            reader.at("scale").fail("expected a scale > 0 (a number or [sx, sy, sz]), found " + scale->dump());
    }
    reader.read("rotate_deg", options.transform.rotateDeg);
    reader.read("translate", options.transform.translate);
    reader.read("smooth", options.smooth);
    reader.read("file_materials", options.fileMaterials);
    // Any other name is read as OBJ, as before there were other formats (OBJ
    // has no signature to tell it by).
    const MeshFormat format = meshFormatOfExtension(file).value_or(MeshFormat::Obj);
    const size_t before = context.scene.triangles.size();
    std::vector<std::string> meshWarnings;
    const bool hasMaterials = format == MeshFormat::Obj || format == MeshFormat::Gltf || format == MeshFormat::Glb;
    if (options.fileMaterials && !hasMaterials)
        reader.at("file_materials").fail("takes an OBJ's .mtl or a glTF's materials; " + file + " is " +
                                         describeMeshFormat(format) + ", whose meshes take \"material\"");
    if (format == MeshFormat::Obj)
        appendObjMesh(context.baseDir / file, file, reader.at("file"), options, context.scene, meshWarnings);
    else
        appendLibraryMesh(context.baseDir / file, format, file, reader.at("file"), options, context.scene,
                          meshWarnings);
    for (const std::string& warning : meshWarnings) context.warn(reader.at("file"), warning);
    size_t degenerate = 0;
    for (size_t i = before; i < context.scene.triangles.size(); ++i)
        degenerate += zeroAreaInFloat64(context.scene.triangles[i]);
    if (degenerate)
        context.warn(where, std::to_string(degenerate) + " zero-area triangle(s) in " + file + "; they are kept");
}

struct ObjectKind {
    std::string_view type;
    void (*parse)(const Json& entry, const Location& where, ObjectContext& context);
};
constexpr ObjectKind kObjectKinds[] = {
    {"sphere", parseSphere},
    {"triangle", parseTriangle},
    {"cylinder", parseCylinder},
    {"mesh", parseMesh},
};

}  // namespace

ObjectParser::ObjectParser(Scene& scene, const std::filesystem::path& baseDir, const Location& section)
    : context_(new Context{scene, baseDir, {}, section, 0, {}, {}}) {
    for (uint32_t i = 0; i < scene.materials.size(); ++i) context_->materialIndex.emplace(scene.materials[i].name, i);
}

ObjectParser::~ObjectParser() = default;

void ObjectParser::parse(const Json& entry, std::size_t index) {
    context_->entry = index;
    const Location where = context_->section.index(index);
    const ObjectKind& kind = readKind<ObjectKind>(kObjectKinds, entry, where, "object");
    kind.parse(entry, where, *context_);
}

bool ObjectParser::parsePlain(std::string_view text, std::size_t index) {
    const std::optional<PlainObject> object = readPlainObject(text);
    return object && appendPlain(*object, index);
}

void ObjectParser::reserve(std::size_t spheres, std::size_t triangles, std::size_t cylinders) {
    Scene& scene = context_->scene;
    scene.spheres.reserve(scene.spheres.size() + spheres);
    context_->sphereEntries.reserve(context_->sphereEntries.size() + spheres);
    scene.triangles.reserve(scene.triangles.size() + triangles);
    scene.cylinders.reserve(scene.cylinders.size() + cylinders);
}

bool ObjectParser::appendPlain(const PlainObject& object, std::size_t index) {
    Context& c = *context_;
    if (c.lastMaterial == UINT32_MAX || object.material != c.lastMaterialName) {
        const auto found = c.materialIndex.find(object.material);
        if (found == c.materialIndex.end()) return false;
        c.lastMaterialName = object.material;
        c.lastMaterial = found->second;
    }
    const uint32_t materialIndex = c.lastMaterial;
    // What parse() would refuse (requirePositive) or warn about is left to it.
    switch (object.kind) {
        case PlainObject::Kind::Sphere: {
            if (!(object.radius > 0.0f)) return false;
            Sphere sphere;
            sphere.center = object.points[0];
            sphere.radius = object.radius;
            sphere.material = materialIndex;
            c.scene.spheres.push_back(sphere);
            c.sphereEntries.push_back(uint32_t(index));
            return true;
        }
        case PlainObject::Kind::Triangle: {
            Triangle triangle;
            triangle.v0 = object.points[0];
            triangle.v1 = object.points[1];
            triangle.v2 = object.points[2];
            triangle.material = materialIndex;
            if (zeroAreaInFloat64(triangle)) return false;
            c.scene.triangles.push_back(triangle);
            return true;
        }
        case PlainObject::Kind::Cylinder: {
            Cylinder cylinder;
            cylinder.base = object.points[0];
            cylinder.top = object.points[1];
            cylinder.radius = object.radius;
            cylinder.caps = object.caps.value_or(cylinder.caps);
            cylinder.material = materialIndex;
            if (!(cylinder.radius > 0.0f) || cylinder.base == cylinder.top) return false;
            c.scene.cylinders.push_back(cylinder);
            return true;
        }
    }
    return false;
}

void ObjectParser::finish(std::vector<std::string>& warnings) {
    Context& c = *context_;
    const std::vector<DuplicateSphere> duplicates = findDuplicateSpheres(c.scene.spheres, c.sphereEntries);
    auto pending = c.warnings.begin();
    for (const DuplicateSphere& duplicate : duplicates) {
        for (; pending != c.warnings.end() && pending->first <= duplicate.entry; ++pending)
            warnings.push_back(std::move(pending->second));
        warnings.push_back(c.section.index(duplicate.entry)
                               .describe("sphere has the same center and radius as " +
                                         c.section.index(duplicate.firstEntry).path() + "; both are kept"));
    }
    for (; pending != c.warnings.end(); ++pending) warnings.push_back(std::move(pending->second));
    c.warnings.clear();
}

void parseObjects(const Json& section, const Location& where, const std::filesystem::path& baseDir, Scene& scene,
                  std::vector<std::string>& warnings) {
    requireArray(section, where);
    ObjectParser parser(scene, baseDir, where);
    for (std::size_t i = 0; i < section.size(); ++i) parser.parse(section[i], i);
    parser.finish(warnings);
}

}  // namespace rt
