// Inputs written to break the readers (issue 21): nesting deep enough to
// overflow a recursive parser's stack, numbers longer than 19 digits, OBJ
// indices past 2^32, huge names echoed into messages, and files outside the
// folders a scene may read.
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "input_file.h"
#include "json_document.h"
#include "scene_loader.h"
#include "scene_test_util.h"

namespace rt::test {
namespace {

namespace fs = std::filesystem;

std::string sphereAt(const std::string& x, const std::string& radius = "1") {
    return sceneWith("", R"({"type": "sphere", "center": [)" + x + R"(, 0, 0], "radius": )" + radius +
                             R"(, "material": "m"})");
}

float sphereX(const std::string& x) { return parseText(sphereAt(x)).scene.spheres.at(0).center.x; }

// Nesting N levels below "objects", as [[[...]]] or {"a":{"a":...}}.
std::string nestedScene(std::size_t levels, bool objects) {
    std::string open, close;
    for (std::size_t i = 0; i < levels; ++i) {
        open += objects ? R"({"a":)" : "[";
        close += objects ? "}" : "]";
    }
    return sceneWith(R"(, "render": )" + open + "1" + close);
}

TEST(DeepNesting, IsAnErrorWithThePlaceNotAStackOverflow) {
    // 200 000 levels overflow the 8 MB stack of a reader whose recursion
    // follows the input (on 31cd6c6 about 15 000 did).
    for (bool objects : {false, true}) {
        const std::string message = errorFor(nestedScene(200000, objects));
        EXPECT_NE(message.find("arrays and objects nest deeper than " + std::to_string(kMaxJsonNesting) + " levels"),
                  std::string::npos)
            << message.substr(0, 300);
        EXPECT_EQ(message.rfind("test.json: 1:", 0), 0u) << message.substr(0, 300);
        EXPECT_LT(message.size(), 1000u);
    }
}

TEST(DeepNesting, TheDocumentedDepthIsAccepted) {
    // The top level is depth 1 and "render"'s value depth 2: kMaxJsonNesting - 1
    // more levels fit, and the reader gets as far as the unknown key.
    const std::string message = errorFor(nestedScene(kMaxJsonNesting - 1, true));
    EXPECT_NE(message.find("render: unknown key \"a\""), std::string::npos) << message;
    EXPECT_NE(errorFor(nestedScene(kMaxJsonNesting, true)).find("nest deeper"), std::string::npos);
}

TEST(LongNumbers, MeanTheirValue) {
    // What printf("%.20f", 1.5) writes: 21 significant digits. 31cd6c6 read it as 0.
    EXPECT_EQ(sphereX("1.50000000000000000000"), 1.5f);
    EXPECT_EQ(sphereX("-2.25000000000000000000000000000000000000"), -2.25f);
    EXPECT_EQ(sphereX("12345678901234567890123"), 12345678901234567890123.0f);
    EXPECT_EQ(sphereX("100000000000000000000000000e-26"), 1.0f);
}

TEST(LongNumbers, AreRoundedOnceToFloat) {
    // 1 + 2^-24 + 2^-60 rounds to the double 1 + 2^-24, halfway between the
    // floats 1 and 1 + 2^-23, which float() then rounds to even: 1. Rounded
    // once, the text is above the midpoint: 1 + 2^-23.
    const float above = std::ldexp(1.0f, -23) + 1.0f;
    EXPECT_EQ(sphereX("1.0000000596046447762579867"), above);
    // Exactly the midpoint stays ties-to-even, and just below it rounds down.
    EXPECT_EQ(sphereX("1.000000059604644775390625"), 1.0f);
    EXPECT_EQ(sphereX("1.0000000596046447753906249"), 1.0f);
}

TEST(LongNumbers, IntegersWrittenLongStillCount) {
    const std::string scene = sceneWith(R"(, "render": {"width": 64.0000000000000000000000, "height": 36})");
    EXPECT_EQ(parseText(scene).scene.render.width, 64);
}

TEST(Underflow, IsNamedNotCalledNotPositive) {
    const std::string message = errorFor(sphereAt("0", "1e-101"));
    EXPECT_NE(message.find("objects[0].radius: number 1e-101 underflows a 32-bit float"), std::string::npos)
        << message;
    const std::string tiny = errorFor(sphereAt("1e-400"));
    EXPECT_NE(tiny.find("number 1e-400 (at objects[0].center[0]) underflows to 0"), std::string::npos) << tiny;
    EXPECT_EQ(sphereX("0e-400"), 0.0f);  // zero written with an exponent is still zero
}

TEST(LongText, IsQuotedAsAnExcerpt) {
    const std::string name(1 << 20, 'x');
    const std::string scene = R"({"camera": {"eye": [0, 0, -5], "look_at": [0, 0, 0]}, "materials": {"m": {}},
        "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": ")" + name + R"("}]})";
    const std::string message = errorFor(scene);
    EXPECT_NE(message.find("undefined material \"xxxxxxxx"), std::string::npos) << message.substr(0, 300);
    EXPECT_NE(message.find("...\" (1048576 bytes)"), std::string::npos) << message.substr(0, 300);
    EXPECT_LT(message.size(), 300u);
    // A long key is shortened in the JSON path too.
    const std::string key = sceneWith(R"(, "materials2": {")" + name + R"(": 1})");
    EXPECT_LT(errorFor(key).size(), 300u);
    const std::string material = R"({"camera": {"eye": [0, 0, -5], "look_at": [0, 0, 0]}, "materials": {")" + name +
                                 R"(": {"kd": -1}}, "objects": []})";
    const std::string kd = errorFor(material);
    EXPECT_NE(kd.find("materials[\"xxxx"), std::string::npos) << kd.substr(0, 300);
    EXPECT_LT(kd.size(), 300u);
}

class SceneFolder : public ::testing::Test {
protected:
    fs::path root = fs::temp_directory_path() / ("rt_read_scope_" + std::to_string(::getpid()));
    fs::path sceneDir = root / "scene";
    fs::path outside = root / "outside";
    void SetUp() override {
        fs::create_directories(sceneDir / "models");
        fs::create_directories(outside);
        const char* triangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
        std::ofstream(sceneDir / "models" / "inside.obj") << triangle;
        std::ofstream(outside / "secret.obj") << "SECRET-TOKEN 1 2 3\n";
        fs::create_symlink(outside / "secret.obj", sceneDir / "link.obj");
    }
    void TearDown() override {
        allowReadsUnder({});
        fs::remove_all(root);
    }
    fs::path writeScene(const std::string& meshFile) {
        const fs::path scene = sceneDir / "scene.json";
        std::ofstream(scene) << sceneWith("", R"({"type": "mesh", "file": ")" + meshFile + R"(", "material": "m"})");
        return scene;
    }
};

TEST_F(SceneFolder, MeshesUnderTheScenesFolderAreRead) {
    EXPECT_EQ(loadSceneFile(writeScene("models/inside.obj")).scene.triangles.size(), 1u);
    EXPECT_EQ(loadSceneFile(writeScene((sceneDir / "models/./inside.obj").string())).scene.triangles.size(), 1u);
}

TEST_F(SceneFolder, PathsLeadingOutAreRefusedBeforeReading) {
    for (const std::string& file : {std::string("../outside/secret.obj"), (outside / "secret.obj").string(),
                                   std::string("link.obj"), std::string("models/../../outside/secret.obj"),
                                   std::string("/etc/passwd")}) {
        const std::string message = errorLoading(writeScene(file));
        EXPECT_NE(message.find("objects[0].file: " + file + ": "), std::string::npos) << message;
        EXPECT_NE(message.find("outside the folders this scene may read (" + fs::canonical(sceneDir).string() + ")"),
                  std::string::npos)
            << message;
        EXPECT_NE(message.find("--allow-read DIR or $RAYTRACE_ALLOW_READ"), std::string::npos) << message;
        EXPECT_EQ(message.find("SECRET"), std::string::npos) << message;
        EXPECT_EQ(message.find("root:"), std::string::npos) << message;
    }
    EXPECT_NE(errorLoading(writeScene("link.obj")).find("resolves to " + fs::canonical(outside).string()),
              std::string::npos);
}

TEST_F(SceneFolder, AllowReadWidensIt) {
    allowReadsUnder({outside});
    // Now read, so its content is a parse error (which may quote it: the scene may read it).
    EXPECT_NE(errorLoading(writeScene("../outside/secret.obj")).find("secret.obj"), std::string::npos);
    EXPECT_EQ(errorLoading(writeScene("../outside/secret.obj")).find("outside the folders"), std::string::npos);
    EXPECT_THROW(allowReadsUnder({root / "missing"}), InputError);
}

TEST_F(SceneFolder, TheEnvironmentVariableWidensItAndIsChecked) {
    ::setenv(kAllowReadVariable, (root.string() + ":" + outside.string()).c_str(), 1);
    allowReadsUnder({});
    EXPECT_EQ(errorLoading(writeScene("link.obj")).find("outside the folders"), std::string::npos);
    ::setenv(kAllowReadVariable, (root.string() + "::" + outside.string()).c_str(), 1);
    EXPECT_THROW(allowReadsUnder({}), InputError);
    ::setenv(kAllowReadVariable, (root / "missing").c_str(), 1);
    try {
        allowReadsUnder({});
        ADD_FAILURE() << "a missing folder was accepted";
    } catch (const InputError& error) {
        EXPECT_NE(std::string(error.what()).find("$RAYTRACE_ALLOW_READ: " + (root / "missing").string()),
                  std::string::npos)
            << error.what();
    }
    ::unsetenv(kAllowReadVariable);
}

}  // namespace
}  // namespace rt::test
