#include "scene_loader.h"

#include <cerrno>
#include <climits>
#include <cstring>
#include <fstream>
#include <iostream>
#include <system_error>

#include "json_document.h"
#include "json_reader.h"
#include "scene_sections.h"

namespace rt {

namespace {

constexpr int kFormatVersion = 1;

// File-level failures have no JSON position, so they read "<file>: <message>".
[[noreturn]] void failFile(const std::string& file, const std::string& message) {
    throw SceneError(file + ": " + message);
}

// istream::read, unlike `ostream << rdbuf()`, turns a failing read(2) (EIO)
// into badbit on `in`, so the callers can tell a read error from an empty file.
std::string readAll(std::istream& in) {
    std::string text;
    char chunk[1 << 16];
    while (in.read(chunk, sizeof chunk) || in.gcount() > 0) text.append(chunk, size_t(in.gcount()));
    return text;
}

std::string readSceneFile(const std::filesystem::path& path, const std::string& file) {
    std::error_code error;
    const auto status = std::filesystem::status(path, error);
    if (status.type() == std::filesystem::file_type::not_found) failFile(file, "no such scene file");
    if (error) failFile(file, "cannot open scene file: " + error.message());
    if (std::filesystem::is_directory(status)) failFile(file, "is a directory; expected a scene file (.json)");
    std::ifstream in(path, std::ios::binary);
    if (!in) failFile(file, std::string("cannot open scene file: ") + std::strerror(errno));
    std::string text = readAll(in);
    if (in.bad()) failFile(file, std::string("cannot read scene file: ") + std::strerror(errno));
    return text;
}

}  // namespace

LoadedScene loadSceneFile(const std::filesystem::path& path) {
    if (path == "-") {
        std::string text = readAll(std::cin);
        if (std::cin.bad()) failFile("<stdin>", std::string("cannot read standard input: ") + std::strerror(errno));
        return parseScene(text, "<stdin>", std::filesystem::current_path());
    }
    const std::string file = path.string();
    const std::string text = readSceneFile(path, file);
    return parseScene(text, file, path.parent_path());
}

// Top level: version (1 if present), camera and objects (required), render,
// methods, lights, materials (optional; empty or default when absent).
// baseDir resolves the relative paths of mesh files.
LoadedScene parseScene(std::string_view text, const std::string& displayName,
                       const std::filesystem::path& baseDir) {
    const Json document = parseJsonDocument(text, displayName);
    const Location top(displayName);
    if (!document.is_object()) top.fail("expected a JSON object with the scene, found " + describeValue(document));
    const ObjectReader reader(document, top,
                              {"version", "camera", "render", "methods", "lights", "materials", "objects"});

    int version = kFormatVersion;
    reader.readInt("version", version, INT_MIN, INT_MAX);
    if (version != kFormatVersion) {
        reader.at("version").fail("unsupported scene version " + std::to_string(version) + "; expected " +
                                  std::to_string(kFormatVersion));
    }

    LoadedScene loaded;
    Scene& scene = loaded.scene;
    scene.camera = parseCamera(reader.require("camera"), reader.at("camera"));
    if (const Json* render = reader.find("render")) scene.render = parseRender(*render, reader.at("render"));
    if (const Json* methods = reader.find("methods")) scene.methods = parseMethods(*methods, reader.at("methods"));
    if (const Json* lights = reader.find("lights")) scene.lights = parseLights(*lights, reader.at("lights"));
    if (const Json* materials = reader.find("materials")) {
        scene.materials = parseMaterials(*materials, reader.at("materials"));
    }
    parseObjects(reader.require("objects"), reader.at("objects"), baseDir, scene, loaded.warnings);
    return loaded;
}

}  // namespace rt
