// Helpers shared by the scene tests.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include <gtest/gtest.h>

#include "scene_loader.h"

namespace rt::test {

inline LoadedScene parseText(std::string_view text) {
    return parseScene(text, "test.json", ".");
}

// The SceneError message load() throws, or a test failure (naming `what`) if it throws none.
template <class Load>
std::string sceneErrorOf(Load&& load, const std::string& what) {
    try {
        load();
    } catch (const SceneError& error) {
        return error.what();
    }
    ADD_FAILURE() << "expected a SceneError " << what;
    return {};
}

// The SceneError message for text, or a test failure if it parses.
inline std::string errorFor(std::string_view text) {
    return sceneErrorOf([&] { parseText(text); }, "for:\n" + std::string(text));
}

// The SceneError message for loading the file at path, or a test failure if it loads.
inline std::string errorLoading(const std::filesystem::path& path) {
    return sceneErrorOf([&] { loadSceneFile(path); }, "loading " + path.string());
}

// A minimal valid scene with `extra` spliced in as further top-level members
// (each starting with a comma) and `objects` as the objects array body.
inline std::string sceneWith(std::string_view extra, std::string_view objects = "") {
    return std::string(R"({"camera": {"eye": [0, 0, -5], "look_at": [0, 0, 0]},)") +
           R"( "materials": {"m": {}}, "objects": [)" + std::string(objects) + "]" + std::string(extra) + "}";
}

}  // namespace rt::test
