// Valid scenes: every field lands where it belongs, defaults come from scene.h,
// and degenerate geometry is kept with a warning.
#include <gtest/gtest.h>

#include "scene_test_util.h"

namespace rt {
namespace {

using test::errorFor;
using test::parseText;
using test::sceneWith;

constexpr std::string_view kFullScene = R"({
  "version": 1,
  "camera": {"eye": [0, 1.5, -6], "look_at": [0, 0.7, 0], "up": [0, 0, 1], "fov_y_deg": 35},
  "render": {"width": 1920, "height": 1080, "max_depth": 7, "background": [0.1, 0.2, 0.3], "ambient": [0.4, 0.5, 0.6]},
  "methods": {"triangle": "cramer", "sphere": "naive", "cylinder": "basic", "offset": "scaled",
              "epsilon": 0.002, "precision": "float64"},
  "lights": [{"type": "point", "position": [4, 8, -6], "intensity": [1, 0.5, 0.25]},
             {"type": "point", "position": [-1, 2, 3]}],
  "materials": {
    "mirror": {"ka": [0.1, 0.2, 0.3], "kd": [0.5, 0.6, 0.7], "ks": [0.6, 0.7, 0.8], "shininess": 100, "reflectivity": 0.8},
    "matte": {"kd": [0.9, 0.1, 0.1]}
  },
  "objects": [
    {"type": "sphere", "center": [0, 1, 0], "radius": 1, "material": "mirror"},
    {"type": "triangle", "vertices": [[-3, 0, 3], [-1, 0, 3], [-2, 2.5, 3.5]], "material": "matte"},
    {"type": "cylinder", "base": [1.2, 0, -1.8], "top": [1.2, 1.2, -1.8], "radius": 0.35, "caps": false, "material": "mirror"}
  ]
})";

void expectVec(const glm::vec3& actual, float x, float y, float z) {
    EXPECT_EQ(actual, glm::vec3(x, y, z));
}

TEST(ParseScene, ReadsEveryFieldOfAFullScene) {
    const LoadedScene loaded = parseText(kFullScene);
    const Scene& s = loaded.scene;
    EXPECT_TRUE(loaded.warnings.empty());

    expectVec(s.camera.eye, 0.0f, 1.5f, -6.0f);
    expectVec(s.camera.lookAt, 0.0f, 0.7f, 0.0f);
    expectVec(s.camera.up, 0.0f, 0.0f, 1.0f);
    EXPECT_EQ(s.camera.fovYDeg, 35.0f);

    EXPECT_EQ(s.render.width, 1920);
    EXPECT_EQ(s.render.height, 1080);
    EXPECT_EQ(s.render.maxDepth, 7);
    expectVec(s.render.background, 0.1f, 0.2f, 0.3f);
    expectVec(s.render.ambient, 0.4f, 0.5f, 0.6f);

    EXPECT_EQ(s.methods.triangle, TriangleMethod::Cramer);
    EXPECT_EQ(s.methods.sphere, SphereMethod::Naive);
    EXPECT_EQ(s.methods.cylinder, CylinderMethod::Basic);
    EXPECT_EQ(s.methods.offset, OffsetMethod::Scaled);
    EXPECT_EQ(s.methods.epsilon, 0.002f);
    EXPECT_EQ(s.methods.precision, Precision::Float64);

    ASSERT_EQ(s.lights.size(), 2u);
    expectVec(s.lights[0].position, 4.0f, 8.0f, -6.0f);
    expectVec(s.lights[0].intensity, 1.0f, 0.5f, 0.25f);
    expectVec(s.lights[1].position, -1.0f, 2.0f, 3.0f);
    EXPECT_EQ(s.lights[1].intensity, PointLight{}.intensity);

    ASSERT_EQ(s.materials.size(), 2u);
    const Material& mirror = s.materials[0];
    EXPECT_EQ(mirror.name, "mirror");
    expectVec(mirror.ka, 0.1f, 0.2f, 0.3f);
    expectVec(mirror.kd, 0.5f, 0.6f, 0.7f);
    expectVec(mirror.ks, 0.6f, 0.7f, 0.8f);
    EXPECT_EQ(mirror.shininess, 100.0f);
    EXPECT_EQ(mirror.reflectivity, 0.8f);
    EXPECT_EQ(s.materials[1].name, "matte");
    expectVec(s.materials[1].kd, 0.9f, 0.1f, 0.1f);

    ASSERT_EQ(s.spheres.size(), 1u);
    expectVec(s.spheres[0].center, 0.0f, 1.0f, 0.0f);
    EXPECT_EQ(s.spheres[0].radius, 1.0f);
    EXPECT_EQ(s.spheres[0].material, 0u);

    ASSERT_EQ(s.triangles.size(), 1u);
    expectVec(s.triangles[0].v0, -3.0f, 0.0f, 3.0f);
    expectVec(s.triangles[0].v1, -1.0f, 0.0f, 3.0f);
    expectVec(s.triangles[0].v2, -2.0f, 2.5f, 3.5f);
    EXPECT_EQ(s.triangles[0].material, 1u);

    ASSERT_EQ(s.cylinders.size(), 1u);
    expectVec(s.cylinders[0].base, 1.2f, 0.0f, -1.8f);
    expectVec(s.cylinders[0].top, 1.2f, 1.2f, -1.8f);
    EXPECT_EQ(s.cylinders[0].radius, 0.35f);
    EXPECT_FALSE(s.cylinders[0].caps);
    EXPECT_EQ(s.cylinders[0].material, 0u);
}

TEST(ParseScene, OmittedKeysTakeTheDefaultsOfSceneH) {
    const Scene s = parseText(R"({
      "camera": {"eye": [1, 2, 3], "look_at": [0, 0, 0]},
      "materials": {"plain": {}},
      "lights": [{"type": "point", "position": [0, 5, 0]}],
      "objects": [{"type": "cylinder", "base": [0, 0, 0], "top": [0, 1, 0], "radius": 0.5, "material": "plain"}]
    })")
                        .scene;
    const Camera camera;
    EXPECT_EQ(s.camera.up, camera.up);
    EXPECT_EQ(s.camera.fovYDeg, camera.fovYDeg);

    const RenderSettings render;
    EXPECT_EQ(s.render.width, render.width);
    EXPECT_EQ(s.render.height, render.height);
    EXPECT_EQ(s.render.maxDepth, render.maxDepth);
    EXPECT_EQ(s.render.background, render.background);
    EXPECT_EQ(s.render.ambient, render.ambient);

    const Methods methods;
    EXPECT_EQ(s.methods.triangle, methods.triangle);
    EXPECT_EQ(s.methods.sphere, methods.sphere);
    EXPECT_EQ(s.methods.cylinder, methods.cylinder);
    EXPECT_EQ(s.methods.offset, methods.offset);
    EXPECT_EQ(s.methods.epsilon, methods.epsilon);
    EXPECT_EQ(s.methods.precision, methods.precision);

    EXPECT_EQ(s.lights.at(0).intensity, PointLight{}.intensity);

    const Material material;
    EXPECT_EQ(s.materials.at(0).ka, material.ka);
    EXPECT_EQ(s.materials.at(0).kd, material.kd);
    EXPECT_EQ(s.materials.at(0).ks, material.ks);
    EXPECT_EQ(s.materials.at(0).shininess, material.shininess);
    EXPECT_EQ(s.materials.at(0).reflectivity, material.reflectivity);

    EXPECT_EQ(s.cylinders.at(0).caps, Cylinder{}.caps);
}

TEST(ParseScene, EmptySectionsAreAllowed) {
    const Scene s = parseText(R"({"camera": {"eye": [0, 0, -1], "look_at": [0, 0, 0]},
                                  "render": {}, "methods": {}, "lights": [], "materials": {}, "objects": []})")
                        .scene;
    EXPECT_TRUE(s.lights.empty());
    EXPECT_TRUE(s.materials.empty());
    EXPECT_TRUE(s.spheres.empty() && s.triangles.empty() && s.cylinders.empty());
}

TEST(ParseScene, MaterialIndicesFollowFileOrderNotAlphabetical) {
    const Scene s = parseText(R"({
      "camera": {"eye": [0, 0, -5], "look_at": [0, 0, 0]},
      "materials": {"zinc": {"shininess": 1}, "amber": {"shininess": 2}, "mud": {"shininess": 3}},
      "objects": [
        {"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "mud"},
        {"type": "sphere", "center": [3, 0, 0], "radius": 1, "material": "zinc"},
        {"type": "triangle", "vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 0]], "material": "amber"},
        {"type": "sphere", "center": [6, 0, 0], "radius": 1, "material": "amber"}
      ]
    })")
                        .scene;
    ASSERT_EQ(s.materials.size(), 3u);
    EXPECT_EQ(s.materials[0].name, "zinc");
    EXPECT_EQ(s.materials[1].name, "amber");
    EXPECT_EQ(s.materials[2].name, "mud");
    // Each object's index must point at the material it named.
    ASSERT_EQ(s.spheres.size(), 3u);
    EXPECT_EQ(s.materials[s.spheres[0].material].name, "mud");
    EXPECT_EQ(s.materials[s.spheres[1].material].name, "zinc");
    EXPECT_EQ(s.materials[s.spheres[2].material].name, "amber");
    EXPECT_EQ(s.materials[s.triangles.at(0).material].shininess, 2.0f);
}

TEST(ParseScene, ObjectsKeepFileOrderWithinEachKind) {
    const Scene s = parseText(sceneWith("", R"(
        {"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "m"},
        {"type": "cylinder", "base": [0, 0, 0], "top": [0, 1, 0], "radius": 1, "material": "m"},
        {"type": "sphere", "center": [0, 0, 0], "radius": 2, "material": "m"})"))
                        .scene;
    ASSERT_EQ(s.spheres.size(), 2u);
    EXPECT_EQ(s.spheres[0].radius, 1.0f);
    EXPECT_EQ(s.spheres[1].radius, 2.0f);
    EXPECT_EQ(s.cylinders.size(), 1u);
}

TEST(ParseScene, ZeroAreaTriangleIsKeptWithAWarning) {
    // Collinear: v2 = v0 + 2 (v1 - v0).
    const LoadedScene loaded = parseText(sceneWith("", R"(
        {"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "m"},
        {"type": "triangle", "vertices": [[0, 0, 0], [1, 1, 1], [2, 2, 2]], "material": "m"})"));
    EXPECT_EQ(loaded.scene.triangles.size(), 1u);
    ASSERT_EQ(loaded.warnings.size(), 1u);
    EXPECT_EQ(loaded.warnings[0].rfind("test.json: objects[1]: ", 0), 0u) << loaded.warnings[0];
    EXPECT_NE(loaded.warnings[0].find("zero area"), std::string::npos);
}

TEST(ParseScene, TinyButNonDegenerateTriangleHasNoWarning) {
    // Area ~1e-40 underflows float but not double: it is a real triangle.
    const LoadedScene loaded =
        parseText(sceneWith("", R"({"type": "triangle", "vertices": [[0, 0, 0], [1e-20, 0, 0], [0, 1e-20, 0]],
                                    "material": "m"})"));
    EXPECT_TRUE(loaded.warnings.empty());
}

TEST(ParseScene, ZeroLengthCylinderIsKeptWithAWarning) {
    const LoadedScene loaded = parseText(
        sceneWith("", R"({"type": "cylinder", "base": [1, 2, 3], "top": [1, 2, 3], "radius": 1, "material": "m"})"));
    EXPECT_EQ(loaded.scene.cylinders.size(), 1u);
    ASSERT_EQ(loaded.warnings.size(), 1u);
    EXPECT_EQ(loaded.warnings[0].rfind("test.json: objects[0]: ", 0), 0u) << loaded.warnings[0];
    EXPECT_NE(loaded.warnings[0].find("zero length"), std::string::npos);
}

TEST(ParseScene, DuplicateSphereIsKeptWithAWarningNamingTheFirst) {
    const LoadedScene loaded = parseText(sceneWith("", R"(
        {"type": "sphere", "center": [1, 2, 3], "radius": 1, "material": "m"},
        {"type": "sphere", "center": [1, 2, 3], "radius": 2, "material": "m"},
        {"type": "sphere", "center": [1, 2, 3], "radius": 1, "material": "m"})"));
    EXPECT_EQ(loaded.scene.spheres.size(), 3u);
    ASSERT_EQ(loaded.warnings.size(), 1u);
    EXPECT_EQ(loaded.warnings[0].rfind("test.json: objects[2]: ", 0), 0u) << loaded.warnings[0];
    EXPECT_NE(loaded.warnings[0].find("objects[0]"), std::string::npos);
}

TEST(ParseScene, ToleratesAByteOrderMark) {
    const std::string text = "\xEF\xBB\xBF" + sceneWith("");
    EXPECT_NO_THROW(parseText(text));
}

TEST(ParseScene, SyntaxErrorReportsLineAndColumn) {
    // The stray comma is on line 3, column 12 (the "}" after it is column 13).
    const std::string text = "{\n  \"camera\": {\"eye\": [0, 0, 1],\n    \"up\": 1,}\n}";
    EXPECT_EQ(errorFor(text).rfind("test.json: 3:13: ", 0), 0u) << errorFor(text);
}

TEST(ParseScene, SyntaxErrorColumnCountsCharactersNotBytes) {
    // Two 2-byte characters precede the missing colon on line 2.
    const std::string text = "{\n\"\xC3\xA9\xC3\xA9\" 1}";
    EXPECT_EQ(errorFor(text).rfind("test.json: 2:6: ", 0), 0u) << errorFor(text);
}

TEST(ParseScene, TruncatedFileReportsTheEndOfInput) {
    const std::string text = "{\"camera\": {\"eye\": [0,\n 0";
    EXPECT_EQ(errorFor(text).rfind("test.json: 2:3: ", 0), 0u) << errorFor(text);
}

TEST(ParseScene, InvalidUtf8ReportsItsPosition) {
    const std::string text = "{\n  \"a\xFF\": 1}";
    EXPECT_EQ(errorFor(text), "test.json: 2:5: not valid UTF-8; scene files must be UTF-8 text");
}

TEST(ParseScene, OverflowingNumberReportsPositionAndPath) {
    const std::string error =
        errorFor(sceneWith("", "{\"type\": \"sphere\", \"center\": [0, 0, 0],\n \"radius\": 1e999}"));
    EXPECT_EQ(error.rfind("test.json: 2:12: ", 0), 0u) << error;
    EXPECT_NE(error.find("1e999"), std::string::npos) << error;
    EXPECT_NE(error.find("objects[0].radius"), std::string::npos) << error;
}

TEST(ParseScene, OverflowInsideAnArrayNamesTheElement) {
    const std::string error = errorFor(R"({"camera": {"eye": [0, -1e999, 0]}})");
    EXPECT_NE(error.find("camera.eye[1]"), std::string::npos) << error;
    EXPECT_EQ(error.rfind("test.json: 1:24: ", 0), 0u) << error;
}

TEST(ParseScene, MisspelledKeyGetsASuggestion) {
    const std::string error =
        errorFor(sceneWith("", R"({"type": "sphere", "center": [0, 0, 0], "radus": 1, "material": "m"})"));
    EXPECT_EQ(error, R"(test.json: objects[0]: unknown key "radus"; did you mean "radius"?)");
}

TEST(ParseScene, UnknownKeyWithoutNearMatchListsTheValidKeys) {
    const std::string error = errorFor(sceneWith(R"(, "render": {"colour": [1, 1, 1]})"));
    EXPECT_EQ(error, R"(test.json: render: unknown key "colour"; expected one of "width", "height", )"
                     R"("max_depth", "min_weight", "samples", "aa_threshold", "background", "ambient")");
}

TEST(ParseScene, UnusualMaterialNamesAreQuotedInPaths) {
    const std::string error = errorFor(R"({"camera": {"eye": [0, 0, -5], "look_at": [0, 0, 0]},
        "materials": {"red paint": {"kd": [1, -1, 0]}}, "objects": []})");
    EXPECT_EQ(error.rfind(R"(test.json: materials["red paint"].kd[1]: )", 0), 0u) << error;
}

}  // namespace
}  // namespace rt
