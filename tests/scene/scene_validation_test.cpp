// Range limits: values just inside each limit load, values just outside fail
// with the JSON path of the offending value. (tests/scene/corpus/bad holds one
// file per rejection; these pin the exact edges.)
#include <gtest/gtest.h>

#include "scene_test_util.h"

namespace rt {
namespace {

using test::errorFor;
using test::parseText;
using test::sceneWith;

std::string withCamera(std::string_view camera) {
    return std::string(R"({"camera": )") + std::string(camera) + R"(, "objects": []})";
}
std::string withRender(std::string_view render) {
    return sceneWith(R"(, "render": )" + std::string(render));
}
std::string withMaterial(std::string_view material) {
    return R"({"camera": {"eye": [0, 0, -5], "look_at": [0, 0, 0]}, "materials": {"m": )" + std::string(material) +
           R"(}, "objects": []})";
}

void expectErrorAt(const std::string& text, std::string_view where) {
    const std::string error = errorFor(text);
    EXPECT_EQ(error.rfind("test.json: " + std::string(where) + ": ", 0), 0u) << error;
}

TEST(Validation, FieldOfViewIsAnOpenInterval) {
    EXPECT_EQ(
        parseText(withCamera(R"({"eye": [0, 0, -1], "look_at": [0, 0, 0], "fov_y_deg": 0.001})")).scene.camera.fovYDeg,
        0.001f);
    EXPECT_NO_THROW(parseText(withCamera(R"({"eye": [0, 0, -1], "look_at": [0, 0, 0], "fov_y_deg": 179.99})")));
    expectErrorAt(withCamera(R"({"eye": [0, 0, -1], "look_at": [0, 0, 0], "fov_y_deg": 0})"), "camera.fov_y_deg");
    expectErrorAt(withCamera(R"({"eye": [0, 0, -1], "look_at": [0, 0, 0], "fov_y_deg": 180})"), "camera.fov_y_deg");
}

TEST(Validation, UpMayBeObliqueButNotParallel) {
    // 45 degrees from the view direction still defines a camera basis.
    EXPECT_NO_THROW(parseText(withCamera(R"({"eye": [0, 0, 0], "look_at": [0, 0, 1], "up": [0, 1, 1]})")));
    // Anti-parallel is as degenerate as parallel.
    expectErrorAt(withCamera(R"({"eye": [0, 0, 0], "look_at": [0, 0, 1], "up": [0, 0, -3]})"), "camera.up");
    // Parallel up to float rounding: sin(angle) = 1e-8 is below 1e-6.
    expectErrorAt(withCamera(R"({"eye": [0, 0, 0], "look_at": [0, 0, 1], "up": [1e-8, 0, 1]})"), "camera.up");
    expectErrorAt(withCamera(R"({"eye": [0, 0, 0], "look_at": [0, 0, 1], "up": [0, 0, 0]})"), "camera.up");
}

TEST(Validation, EyeMayBeCloseToLookAtButNotEqual) {
    EXPECT_NO_THROW(parseText(withCamera(R"({"eye": [0, 0, 0], "look_at": [0, 0, 1e-6]})")));
    expectErrorAt(withCamera(R"({"eye": [1, 2, 3], "look_at": [1, 2, 3]})"), "camera.look_at");
}

TEST(Validation, ImageSizeLimitsAreInclusive) {
    const Scene s = parseText(withRender(R"({"width": 16384, "height": 1, "max_depth": 64})")).scene;
    EXPECT_EQ(s.render.width, 16384);
    EXPECT_EQ(s.render.height, 1);
    EXPECT_EQ(s.render.maxDepth, 64);
    EXPECT_EQ(parseText(withRender(R"({"max_depth": 0})")).scene.render.maxDepth, 0);
    expectErrorAt(withRender(R"({"width": 16385})"), "render.width");
    expectErrorAt(withRender(R"({"height": 0})"), "render.height");
    expectErrorAt(withRender(R"({"max_depth": 65})"), "render.max_depth");
}

TEST(Validation, IntegersMayBeWrittenWithAZeroFraction) {
    EXPECT_EQ(parseText(withRender(R"({"width": 800.0, "height": 6e2})")).scene.render.height, 600);
    expectErrorAt(withRender(R"({"width": 800.5})"), "render.width");
    // Far beyond int: must be a range error, not a wrapped conversion.
    expectErrorAt(withRender(R"({"width": 18446744073709551615})"), "render.width");
    expectErrorAt(withRender(R"({"height": -9223372036854775808})"), "render.height");
}

TEST(Validation, MaterialLimitsAreInclusive) {
    EXPECT_NO_THROW(parseText(withMaterial(R"({"shininess": 0, "reflectivity": 0, "ka": [0, 0, 0]})")));
    EXPECT_NO_THROW(parseText(withMaterial(R"({"reflectivity": 1})")));
    expectErrorAt(withMaterial(R"({"reflectivity": 1.0001})"), "materials.m.reflectivity");
    expectErrorAt(withMaterial(R"({"shininess": -0.5})"), "materials.m.shininess");
    expectErrorAt(withMaterial(R"({"ks": [0, 0, -0.001]})"), "materials.m.ks[2]");
}

TEST(Validation, NumbersMustFitAFloat) {
    EXPECT_NO_THROW(parseText(withCamera(R"({"eye": [3e38, 0, 0], "look_at": [0, 0, 0]})")));
    expectErrorAt(withCamera(R"({"eye": [0, 0, 0], "look_at": [0, -4e38, 0]})"), "camera.look_at[1]");
}

TEST(Validation, RadiusMustBePositive) {
    EXPECT_NO_THROW(
        parseText(sceneWith("", R"({"type": "sphere", "center": [0, 0, 0], "radius": 1e-30, "material": "m"})")));
    expectErrorAt(sceneWith("", R"({"type": "sphere", "center": [0, 0, 0], "radius": -0.0, "material": "m"})"),
                  "objects[0].radius");
}

TEST(Validation, VersionMustBeOne) {
    EXPECT_NO_THROW(parseText(sceneWith(R"(, "version": 1)")));
    expectErrorAt(sceneWith(R"(, "version": 2)"), "version");
}

TEST(Validation, DuplicateKeysAreRejectedAtTheirObject) {
    expectErrorAt(R"({"camera": {"eye": [0, 0, 0], "eye": [1, 1, 1]}})", "camera");
    expectErrorAt(R"({"materials": {"a": {}, "b": {}, "a": {}}})", "materials");
    expectErrorAt(R"({"objects": [], "objects": []})", "top level");
}

}  // namespace
}  // namespace rt
