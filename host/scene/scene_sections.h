// One parser per top-level section of a version-1 scene file. Each starts from
// the default-constructed struct of scene.h, so defaults are written only there.
#pragma once

#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "json_document.h"
#include "scene.h"
#include "scene_location.h"

namespace rt {

struct PlainObject;

Camera parseCamera(const Json& section, const Location& where);
RenderSettings parseRender(const Json& section, const Location& where);
Methods parseMethods(const Json& section, const Location& where);
std::vector<PointLight> parseLights(const Json& section, const Location& where);
std::vector<Material> parseMaterials(const Json& section, const Location& where);

// Parses the entries of "objects" one at a time, so the loader can hand each
// over as soon as it is read. Material names resolve against scene.materials,
// which must already be parsed, and mesh files against baseDir; `section` is
// where "objects" is. Degenerate geometry is kept and reported by finish().
class ObjectParser {
public:
    ObjectParser(Scene& scene, const std::filesystem::path& baseDir, const Location& section);
    ~ObjectParser();
    ObjectParser(const ObjectParser&) = delete;
    ObjectParser& operator=(const ObjectParser&) = delete;

    // Appends entry `index` of "objects" to the scene's geometry arrays.
    void parse(const Json& entry, std::size_t index);
    // The same for the entry whose JSON text begins `text`, read without a tree
    // when it is a plain sphere, triangle or cylinder (plain_object_text.h)
    // that parse() would append with no error or warning; otherwise changes
    // nothing and returns false, and the caller parses the entry's tree.
    bool parsePlain(std::string_view text, std::size_t index);
    // The same for an entry readPlainObject has read.
    bool appendPlain(const PlainObject& object, std::size_t index);
    // Room for this many more of each kind.
    void reserve(std::size_t spheres, std::size_t triangles, std::size_t cylinders);
    // After the last entry: appends the warnings, in entry order.
    void finish(std::vector<std::string>& warnings);

    struct Context;

private:
    std::unique_ptr<Context> context_;
};

// Appends the objects to scene's geometry arrays; material names resolve
// against scene.materials, which must already be parsed, and mesh files
// against baseDir. Degenerate geometry is kept and reported in warnings.
void parseObjects(const Json& section, const Location& where, const std::filesystem::path& baseDir, Scene& scene,
                  std::vector<std::string>& warnings);

}  // namespace rt
