// loadSceneFile: reading from disk and stdin, and file-level failures.
#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include <gtest/gtest.h>

#include "scene_loader.h"
#include "scene_test_util.h"

namespace rt {
namespace {

namespace fs = std::filesystem;
using test::errorLoading;

const fs::path kGoodDir = fs::path(RT_SCENE_CORPUS_DIR) / "good";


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

// Points file descriptor 0 at `text` (smaller than a pipe's buffer) while alive;
// the loader reads the descriptor, not std::cin.
class StdinFromText {
public:
    explicit StdinFromText(const std::string& text) {
        int fds[2];
        EXPECT_EQ(::pipe(fds), 0);
        EXPECT_EQ(::write(fds[1], text.data(), text.size()), ssize_t(text.size()));
        ::close(fds[1]);
        saved_ = ::dup(STDIN_FILENO);
        ::dup2(fds[0], STDIN_FILENO);
        ::close(fds[0]);
    }
    ~StdinFromText() {
        ::dup2(saved_, STDIN_FILENO);
        ::close(saved_);
    }

private:
    int saved_ = -1;
};

TEST(SceneFiles, DashReadsStandardInput) {
    std::ifstream file(kGoodDir / "minimal.json");
    std::stringstream text;
    text << file.rdbuf();
    const StdinFromText input(text.str());
    const LoadedScene loaded = loadSceneFile("-");
    EXPECT_EQ(loaded.scene.spheres.size(), 1u);
}

TEST(SceneFiles, StandardInputErrorsAreNamedStdin) {
    const StdinFromText input(R"({"camera": {}})");
    std::string error;
    try {
        loadSceneFile("-");
    } catch (const SceneError& e) {
        error = e.what();
    }
    EXPECT_EQ(error, R"(<stdin>: camera: missing required key "eye")");
}

}  // namespace
}  // namespace rt
