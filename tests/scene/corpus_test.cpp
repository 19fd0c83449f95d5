// Every corpus/bad/NAME.json must fail to load with a SceneError that starts
// with the file's path and contains the fragment in NAME.expect. The CLI tests
// run the real binary over the same files.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "scene_loader.h"

namespace rt {
namespace {

namespace fs = std::filesystem;

const fs::path kBadDir = fs::path(RT_SCENE_CORPUS_DIR) / "bad";

std::vector<std::string> badCaseNames() {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(kBadDir)) {
        if (entry.path().extension() == ".json") names.push_back(entry.path().stem().string());
    }
    std::sort(names.begin(), names.end());
    return names;
}

std::string readFragment(const fs::path& path) {
    std::ifstream in(path);
    std::string line;
    std::getline(in, line);
    return line;
}

class BadScene : public testing::TestWithParam<std::string> {};

TEST_P(BadScene, FailsWithTheExpectedMessage) {
    const fs::path scene = kBadDir / (GetParam() + ".json");
    const fs::path expect = kBadDir / (GetParam() + ".expect");
    ASSERT_TRUE(fs::exists(expect)) << "missing " << expect;
    const std::string fragment = readFragment(expect);
    ASSERT_FALSE(fragment.empty()) << expect << " is empty";
    try {
        loadSceneFile(scene);
        FAIL() << scene << " loaded without error";
    } catch (const SceneError& error) {
        const std::string what = error.what();
        EXPECT_EQ(what.rfind(scene.string() + ": ", 0), 0u) << what;
        EXPECT_NE(what.find(fragment), std::string::npos) << "message: " << what << "\nexpected: " << fragment;
    }
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadScene, testing::ValuesIn(badCaseNames()),
                         [](const testing::TestParamInfo<std::string>& param) { return param.param; });

TEST(BadSceneCorpus, EveryExpectFileHasAScene) {
    for (const auto& entry : fs::directory_iterator(kBadDir)) {
        if (entry.path().extension() != ".expect") continue;
        fs::path scene = entry.path();
        scene.replace_extension(".json");
        EXPECT_TRUE(fs::exists(scene)) << entry.path() << " has no " << scene.filename();
    }
}

}  // namespace
}  // namespace rt
