// loadSceneFile: reading from disk and stdin, and file-level failures.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include <gtest/gtest.h>

#include "scene_loader.h"

namespace rt {
namespace {

namespace fs = std::filesystem;

const fs::path kGoodDir = fs::path(RT_SCENE_CORPUS_DIR) / "good";

std::string errorLoading(const fs::path& path) {
    try {
        loadSceneFile(path);
    } catch (const SceneError& error) {
        return error.what();
    }
    ADD_FAILURE() << "expected a SceneError loading " << path;
    return {};
}

TEST(SceneFiles, EveryGoodCorpusSceneLoads) {
    std::size_t count = 0;
    for (const auto& entry : fs::directory_iterator(kGoodDir)) {
        if (entry.path().extension() != ".json") continue;
        ++count;
        EXPECT_NO_THROW(loadSceneFile(entry.path())) << entry.path();
    }
    EXPECT_GE(count, 3u);
}

TEST(SceneFiles, MissingFileIsNamed) {
    const fs::path path = kGoodDir / "no_such_scene.json";
    EXPECT_EQ(errorLoading(path), path.string() + ": no such scene file");
}

TEST(SceneFiles, MissingDirectoryOnThePathIsNamed) {
    const fs::path path = kGoodDir / "no_such_dir" / "scene.json";
    EXPECT_EQ(errorLoading(path), path.string() + ": no such scene file");
}

TEST(SceneFiles, DirectoryIsRejected) {
    const std::string error = errorLoading(kGoodDir);
    EXPECT_EQ(error.rfind(kGoodDir.string() + ": is a directory", 0), 0u) << error;
}

TEST(SceneFiles, PathsInsideAFileAreNotAFile) {
    // A regular file used as a directory: ENOTDIR, reported like a missing file.
    const fs::path path = kGoodDir / "minimal.json" / "scene.json";
    EXPECT_EQ(errorLoading(path), path.string() + ": no such scene file");
}

TEST(SceneFiles, ErrorsInsideAFileStartWithItsPath) {
    const fs::path path = fs::path(RT_SCENE_CORPUS_DIR) / "bad" / "empty_file.json";
    EXPECT_EQ(errorLoading(path).rfind(path.string() + ": 1:1: ", 0), 0u);
}

TEST(SceneFiles, DashReadsStandardInput) {
    std::ifstream file(kGoodDir / "minimal.json");
    std::stringstream text;
    text << file.rdbuf();
    std::istringstream input(text.str());
    std::streambuf* const saved = std::cin.rdbuf(input.rdbuf());
    const LoadedScene loaded = loadSceneFile("-");
    std::cin.rdbuf(saved);
    EXPECT_EQ(loaded.scene.spheres.size(), 1u);
}

TEST(SceneFiles, StandardInputErrorsAreNamedStdin) {
    std::istringstream input(R"({"camera": {}})");
    std::streambuf* const saved = std::cin.rdbuf(input.rdbuf());
    std::string error;
    try {
        loadSceneFile("-");
    } catch (const SceneError& e) {
        error = e.what();
    }
    std::cin.rdbuf(saved);
    EXPECT_EQ(error, R"(<stdin>: camera: missing required key "eye")");
}

}  // namespace
}  // namespace rt
