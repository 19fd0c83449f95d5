#include "scene_loader.h"

#include <climits>
#include <exception>
#include <new>
#include <optional>

#include "input_file.h"
#include "json_document.h"
#include "json_reader.h"
#include "object_array_text.h"
#include "worker_threads.h"
#include "scene_sections.h"
#include "text_position.h"

namespace rt {

namespace {

constexpr int kFormatVersion = 1;
constexpr InputKind kSceneInput{"scene file", "a scene file (.json)"};

// A ray tree that branches without bound (unboundedRayTree), refused at render.max_depth.
void checkRayTreeBound(const Scene& scene, const Location& top) {
    if (auto problem = unboundedRayTree(scene)) top.key("render").key("max_depth").fail(*problem);
}

// The top level but its objects, checked in this order: an object of known
// keys; version (1 if present), camera (required), render, methods, lights,
// materials (unless read already). Returns the "objects" value (required).
const Json& readTopLevel(const Json& document, const Location& top, Scene& scene, bool materialsRead) {
    if (!document.is_object()) top.fail("expected a JSON object with the scene, found " + describeValue(document));
    const ObjectReader reader(document, top,
                              {"version", "camera", "render", "methods", "lights", "materials", "objects"});

    int version = kFormatVersion;
    reader.readInt("version", version, INT_MIN, INT_MAX);
    if (version != kFormatVersion) {
        reader.at("version").fail("unsupported scene version " + std::to_string(version) + "; expected " +
                                  std::to_string(kFormatVersion));
    }

    scene.camera = parseCamera(reader.require("camera"), reader.at("camera"));
    if (const Json* render = reader.find("render")) scene.render = parseRender(*render, reader.at("render"));
    if (const Json* methods = reader.find("methods")) scene.methods = parseMethods(*methods, reader.at("methods"));
    if (const Json* lights = reader.find("lights")) scene.lights = parseLights(*lights, reader.at("lights"));
    const Json* materials = reader.find("materials");
    if (materials && !materialsRead) scene.materials = parseMaterials(*materials, reader.at("materials"));
    return reader.require("objects");
}

// A large scene read in ranges (object_array_text.h): its objects array
// from the text on several threads, the rest of the document, with that
// array left empty, by simdjson. nullopt, or a SceneError, where the text
// path must read it (which then gives the message).
std::optional<LoadedScene> parseSceneInRanges(std::string_view text, std::size_t capacity,
                                              const std::string& displayName, const std::filesystem::path& baseDir,
                                              const ObjectArrayOptions& options) {
    const std::optional<std::size_t> open = findTopLevelValue(text, "objects");
    if (!open || text[*open] != '[') return std::nullopt;
    const std::optional<ObjectArrayText> array =
        readObjectArrayText(text, *open, workerThreads(options.threads), options.minRangeBytes);
    if (!array) return std::nullopt;

    std::string skeleton;
    skeleton.reserve(*open + 1 + (text.size() - array->close) + kJsonReadPadding);
    skeleton.append(text.substr(0, *open + 1)).append(text.substr(array->close));
    const Json document = parseJsonDocument(skeleton, skeleton.capacity(), displayName);

    LoadedScene loaded;
    Scene& scene = loaded.scene;
    const Location top(displayName);
    readTopLevel(document, top, scene, false);
    ObjectParser objects(scene, baseDir, top.key("objects"));
    std::size_t kinds[3] = {};
    for (const std::vector<ObjectArrayText::Entry>& range : array->ranges)
        for (const ObjectArrayText::Entry& entry : range)
            if (entry.plain) ++kinds[std::size_t(entry.plain->kind)];
    using Kind = PlainObject::Kind;
    objects.reserve(kinds[std::size_t(Kind::Sphere)], kinds[std::size_t(Kind::Triangle)],
                    kinds[std::size_t(Kind::Cylinder)]);
    std::size_t index = 0;
    for (const std::vector<ObjectArrayText::Entry>& range : array->ranges) {
        for (const ObjectArrayText::Entry& entry : range) {
            if (!entry.plain || !objects.appendPlain(*entry.plain, index)) {
                // Its tree, as the text path builds it: an object no deeper
                // than that path allows at this depth (the document, then the array).
                const std::size_t length = entry.plain ? entry.plain->length : entry.extent.length;
                if (text[entry.offset] != '{' || entry.extent.depth + 2 > kMaxJsonNesting) return std::nullopt;
                objects.parse(parseJsonDocument(text.substr(entry.offset, length), capacity - entry.offset, displayName),
                              index);
            }
            ++index;
        }
    }
    objects.finish(loaded.warnings);
    checkRayTreeBound(scene, top);
    return loaded;
}

// The text path: simdjson walks the whole document. When "materials" comes
// before "objects" and is valid, each object is parsed as soon as it is read
// and never kept as JSON. The first object error waits until the whole text
// is read and the sections before it are checked, so which error is reported
// does not depend on the streaming. baseDir resolves the relative paths of
// mesh files. `capacity` bytes may be read from text.data() (see
// parseJsonDocument).
LoadedScene parseSceneText(std::string_view text, std::size_t capacity, const std::string& displayName,
                           const std::filesystem::path& baseDir, const ObjectArrayOptions& options) {
    const SceneReadScope readScope(baseDir);  // the files it refers to lie under its folder
    if (text.size() >= options.minBytes) {
        const std::size_t opened = openedInputCount();
        try {
            if (std::optional<LoadedScene> loaded = parseSceneInRanges(text, capacity, displayName, baseDir, options))
                return std::move(*loaded);
        } catch (const SceneError&) {  // read again below, for that path's message
        } catch (const std::bad_alloc&) {  // the ranges' memory is free again; the text path may need less
        }
        forgetOpenedInputsAfter(opened);
    }

    LoadedScene loaded;
    Scene& scene = loaded.scene;
    const Location top(displayName);
    const Location objectsAt = top.key("objects");
    std::optional<ObjectParser> streamed;
    std::exception_ptr objectError;
    const ArrayStream stream{
        "objects",
        [&](const Json& topLevelSoFar) {
            const auto materials = topLevelSoFar.find("materials");
            if (materials == topLevelSoFar.end()) return false;
            try {
                scene.materials = parseMaterials(*materials, top.key("materials"));
            } catch (const SceneError&) {
                return false;
            }
            streamed.emplace(scene, baseDir, objectsAt);
            return true;
        },
        [&](Json entry, std::size_t index) {
            if (objectError) return;
            try {
                streamed->parse(entry, index);
            } catch (const SceneError&) {
                objectError = std::current_exception();
            }
        },
        // After an object error the rest are only checked for syntax, as trees.
        [&](std::string_view entryText, std::size_t index) { return !objectError && streamed->parsePlain(entryText, index); }};
    const Json document = parseJsonDocument(text, capacity, displayName, &stream);

    const Json& objects = readTopLevel(document, top, scene, streamed.has_value());
    if (streamed) {
        if (objectError) std::rethrow_exception(objectError);
        streamed->finish(loaded.warnings);
    } else {
        parseObjects(objects, objectsAt, baseDir, scene, loaded.warnings);
    }
    checkRayTreeBound(scene, top);
    return loaded;
}

}  // namespace

std::optional<std::string> unboundedRayTree(const Scene& scene) {
    const RenderSettings& r = scene.render;
    if (r.maxDepth <= kMaxBranchingDepth || r.minWeight > 0.0f) return std::nullopt;
    for (const Material& m : scene.materials) {
        if (!(m.reflectivity > 0.0f && m.transparency > 0.0f)) continue;
        return "max_depth " + std::to_string(r.maxDepth) + " with material " + quotedExcerpt(m.name) +
               ", which has both reflectivity and transparency, allows 2^" + std::to_string(r.maxDepth + 1) +
               " - 1 rays per camera ray; use max_depth <= " + std::to_string(kMaxBranchingDepth) +
               " or set render.min_weight > 0 to stop tracing rays of small path weight";
    }
    return std::nullopt;
}

LoadedScene loadSceneFile(const std::filesystem::path& path) {
    const bool isStdin = path == "-";
    const std::string file = isStdin ? "<stdin>" : path.string();
    takeOpenedInputs();  // only this load's
    TextInput input = readTextInput(path, kSceneInput, file, kJsonReadPadding);
    if (input.nulByte) {
        // The read stopped at the chunk with the NUL; report whichever problem comes first.
        const std::string_view before = std::string_view(input.text).substr(0, *input.nulByte);
        if (const auto bad = findInvalidUtf8(before)) {
            failAt(file, toString(positionOfByte(input.text, *bad)), "not valid UTF-8; scene files must be UTF-8 text");
        }
        failAt(file, toString(positionOfByte(input.text, *input.nulByte)),
               "NUL byte; scene files must be UTF-8 JSON text");
    }
    LoadedScene loaded = parseSceneText(input.text, input.text.capacity(), file,
                                        isStdin ? std::filesystem::current_path() : path.parent_path(), {});
    loaded.inputs = takeOpenedInputs();
    return loaded;
}

LoadedScene parseScene(std::string_view text, const std::string& displayName, const std::filesystem::path& baseDir,
                       const ObjectArrayOptions& options) {
    return parseSceneText(text, text.size(), displayName, baseDir, options);
}

}  // namespace rt
