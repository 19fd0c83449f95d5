// Refraction and the ray tree in whole renders (issue 13), checked against
// what the geometry and the colour rule colour = local + kr·reflected +
// kt·refracted imply, computed here — never against earlier renders.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "gpu_scene.h"
#include "driver_facts.h"
#include "gpu_test_env.h"
#include "image.h"
#include "renderer.h"
#include "scene_loader.h"

namespace rt::test {
namespace {

Scene sceneFrom(const std::string& json) { return parseScene(json, "test.json", ".").scene; }

Image renderScene(const Scene& scene, vk::RenderStats* statsOut = nullptr, Accel accel = Accel::Auto) {
    vk::RenderStats stats;
    PackOptions options;
    options.accel = accel;
    options.countRays = statsOut != nullptr;
    Image image = vk::render(gpuContext(), packScene(scene, options), {}, stats);
    if (statsOut) *statsOut = stats;
    return image;
}

// A camera looking down +z at a backdrop lit by ambient light only (no point
// lights, so shadow feelers play no part), optionally with more objects.
std::string backdropScene(const std::string& materials, const std::string& objects, const std::string& render = "") {
    return R"({"version": 1,
      "camera": {"eye": [0, 0, -6], "look_at": [0, 0, 0], "fov_y_deg": 40},
      "render": {"width": 96, "height": 72, "max_depth": 5, "background": [0.2, 0.4, 0.8], "ambient": [1, 1, 1])" +
           render + R"(},
      "materials": {"wall": {"ka": [0.9, 0.5, 0.1], "kd": [0, 0, 0], "ks": [0, 0, 0]},
                    "stripe": {"ka": [0.1, 0.7, 0.3], "kd": [0, 0, 0], "ks": [0, 0, 0]})" +
           materials + R"(},
      "objects": [
        {"type": "triangle", "vertices": [[-3.1, -2.3, 4], [2.7, -2.9, 4], [1.3, 3.3, 4]], "material": "wall"},
        {"type": "sphere", "center": [-1.5, 1.2, 3], "radius": 0.6, "material": "stripe"})" +
           objects + "]}";
}

float maxDifference(const Image& a, const Image& b) {
    float worst = 0.0f;
    for (size_t i = 0; i < a.rgba.size(); ++i) worst = std::max(worst, std::abs(a.rgba[i] - b.rgba[i]));
    return worst;
}

TEST(RayTree, ClearSphereOfIndexOneIsInvisible) {
    // ka = kd = ks = 0, kr = 0, kt = 1, ior 1: every ray through it goes on
    // unbent and unweakened, so each pixel is what it is without the sphere.
    const std::string clear = R"(, "clear": {"ka": [0, 0, 0], "kd": [0, 0, 0], "ks": [0, 0, 0],
                                            "transparency": 1, "ior": 1})";
    Image without = renderScene(sceneFrom(backdropScene(clear, "")));
    Image with = renderScene(sceneFrom(backdropScene(
        clear, R"(, {"type": "sphere", "center": [0.3, -0.2, 0], "radius": 1.8, "material": "clear"})")));
    EXPECT_LE(maxDifference(with, without), 1.0f / 255.0f);
}

TEST(RayTree, TransmittedWeightsMultiplyAlongThePath) {
    // Two clear panes (ior 1, no local light) in front of the backdrop: the
    // backdrop seen through both is weighted kt1·kt2; each pane's ray counts
    // as a refraction ray.
    const std::string panes = R"(, "pane1": {"ka": [0, 0, 0], "kd": [0, 0, 0], "ks": [0, 0, 0], "transparency": 0.5, "ior": 1},
                                   "pane2": {"ka": [0, 0, 0], "kd": [0, 0, 0], "ks": [0, 0, 0], "transparency": 0.8, "ior": 1})";
    const std::string objects =
        R"(, {"type": "triangle", "vertices": [[-40, -40, -2], [40, -40, -2], [0, 40, -2]], "material": "pane1"},
           {"type": "triangle", "vertices": [[-40, -40, -1], [0, 40, -1], [40, -40, -1]], "material": "pane2"})";
    vk::RenderStats stats;
    Scene scene = sceneFrom(backdropScene(panes, objects));
    Image seen = renderScene(scene, &stats);
    Image bare = renderScene(sceneFrom(backdropScene(panes, "")));
    for (size_t i = 0; i < seen.rgba.size(); i += 4)
        for (int c = 0; c < 3; ++c) ASSERT_NEAR(seen.rgba[i + c], 0.4f * bare.rgba[i + c], 1e-6f) << "texel " << i;
    const uint64_t pixels = uint64_t(scene.render.width) * scene.render.height;
    EXPECT_EQ(stats.primaryRays, pixels);
    EXPECT_EQ(stats.refractionRays, 2 * pixels);
    EXPECT_EQ(stats.reflectionRays, 0u);
    EXPECT_EQ(stats.totalRays(), 3 * pixels);

    // max_depth 1 stops after the first pane's child: it sees the second pane's (zero) local colour only.
    Scene shallow = scene;
    shallow.render.maxDepth = 1;
    Image cut = renderScene(shallow);
    for (float v : cut.rgba) ASSERT_TRUE(v == 0.0f || v == 1.0f);  // alpha is 1

    // min_weight prunes a child whose path weight (0.5 · 0.8 = 0.4) is below it, and only that one.
    Scene pruned = scene;
    pruned.render.minWeight = 0.45f;
    EXPECT_EQ(maxDifference(renderScene(pruned), cut), 0.0f);
    pruned.render.minWeight = 0.35f;
    EXPECT_EQ(maxDifference(renderScene(pruned), seen), 0.0f);
}

TEST(RayTree, MirrorAndPaneWeightsCombine) {
    // A mirror behind the eye-side pane: colour = kt · (kr · what the mirror sees).
    // The mirror faces the camera through the pane and reflects the background
    // straight back past the pane (kt again): kt² · kr · background.
    const std::string materials =
        R"(, "pane": {"ka": [0, 0, 0], "kd": [0, 0, 0], "ks": [0, 0, 0], "transparency": 0.5, "ior": 1},
           "mirror": {"ka": [0, 0, 0], "kd": [0, 0, 0], "ks": [0, 0, 0], "reflectivity": 0.6})";
    std::string scene = R"({"version": 1,
      "camera": {"eye": [0, 0, -6], "look_at": [0, 0, 0], "fov_y_deg": 20},
      "render": {"width": 32, "height": 24, "max_depth": 5, "background": [0.2, 0.4, 0.8], "ambient": [1, 1, 1]},
      "materials": {"unused": {})" + materials + R"(},
      "objects": [
        {"type": "triangle", "vertices": [[-40, -40, -2], [40, -40, -2], [0, 40, -2]], "material": "pane"},
        {"type": "triangle", "vertices": [[-40, -40, 3], [0, 40, 3], [40, -40, 3]], "material": "mirror"}]})";
    Image image = renderScene(sceneFrom(scene));
    const float expected[3] = {0.5f * 0.6f * 0.5f * 0.2f, 0.5f * 0.6f * 0.5f * 0.4f, 0.5f * 0.6f * 0.5f * 0.8f};
    // The reflected ray also meets the pane from its back face: a second
    // transmission, with the eye behind it (nothing more to hit).
    for (uint32_t y = 0; y < image.height; ++y)
        for (uint32_t x = 0; x < image.width; ++x)
            for (int c = 0; c < 3; ++c) ASSERT_NEAR(image.pixel(x, y)[c], expected[c], 1e-6f) << x << "," << y;
}

TEST(RayTree, DeepBranchingTreeIsRefusedUnlessBoundedByWeight) {
    const std::string glass = R"(, "glass": {"reflectivity": 0.1, "transparency": 0.8})";
    auto withDepth = [&](const std::string& render) {
        std::string json = backdropScene(glass, "", render);
        json.replace(json.find(R"("max_depth": 5, )"), 16, "");
        return sceneFrom(json);
    };
    try {
        withDepth(R"(, "max_depth": 17)");
        ADD_FAILURE() << "max_depth 17 with a branching material loaded";
    } catch (const SceneError& e) {
        const std::string message = e.what();
        EXPECT_NE(message.find("test.json: render.max_depth: max_depth 17"), std::string::npos) << message;
        EXPECT_NE(message.find("\"glass\""), std::string::npos) << message;
        EXPECT_NE(message.find("min_weight"), std::string::npos) << message;
    }
    EXPECT_NO_THROW(withDepth(R"(, "max_depth": 16)"));
    EXPECT_NO_THROW(withDepth(R"(, "max_depth": 40, "min_weight": 0.001)"));
}

TEST(RayTree, TreeTooBigForTheDevicesLoopLimitIsAnErrorNotAWrongImage) {
    // Twenty overlapping spheres that reflect and transmit half each, depth 12:
    // thousands of nodes per camera ray. llvmpipe cuts an invocation's loops
    // short after 65535 iterations on Mesa 22.3 (the device probe measures it);
    // the kernel detects it and the render fails rather than returning the
    // truncated trees. Devices without the limit render it.
    std::string objects;
    for (int z = 0; z < 20; ++z)
        objects += R"(, {"type": "sphere", "center": [)" + std::to_string(0.1 * (z % 3)) + ", " +
                   std::to_string(0.1 * (z % 2)) + ", " + std::to_string(0.3 * z) + R"(], "radius": )" +
                   std::to_string(1.5 + 0.1 * z) + R"(, "material": "bush"})";
    Scene scene = sceneFrom(R"({"version": 1, "camera": {"eye": [0, 0, -8], "look_at": [0, 0, 0]},
      "render": {"width": 16, "height": 8, "max_depth": 12},
      "lights": [{"type": "point", "position": [2, 3, -4]}],
      "materials": {"bush": {"kd": [0.1, 0.1, 0.1], "reflectivity": 0.5, "transparency": 0.5, "ior": 1.3}},
      "objects": [{"type": "sphere", "center": [0, 0, 40], "radius": 1, "material": "bush"})" +
                            objects + "]}");
    if (vk::loopIterationLimit(gpuContext()) == UINT64_MAX) {
        EXPECT_NO_THROW(renderScene(scene));
        return;
    }
    try {
        renderScene(scene);
        ADD_FAILURE() << "a truncated render returned an image";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("65535"), std::string::npos) << e.what();
    }
    scene.render.maxDepth = 8;  // about 15 rays per camera ray: within the limit
    EXPECT_NO_THROW(renderScene(scene));
}

TEST(RayTree, ALoopLimitMessageCountsCameraRaysAndNamesWhatHelps) {
    // One pixel, one sphere, max_depth 1 and 40 000 lights: the shadow feelers
    // alone pass the 65535 iterations of Mesa 22.3's llvmpipe, BVH or not. 31cd6c6 reported 8
    // camera rays (its whole SIMD batch) and advised lowering max_depth.
    std::string lights;
    for (int i = 0; i < 40000; ++i)
        lights += std::string(i ? ", " : "") + R"({"type": "point", "position": [)" + std::to_string(i % 200) + ", 5, " +
                  std::to_string(i / 200) + "]}";
    Scene scene = sceneFrom(R"({"camera": {"eye": [0, 0, -8], "look_at": [0, 0, 0]},
      "render": {"width": 1, "height": 1, "max_depth": 1}, "lights": [)" + lights + R"(],
      "materials": {"m": {"reflectivity": 0.5}},
      "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 3, "material": "m"}]})");
    if (vk::loopIterationLimit(gpuContext()) == UINT64_MAX) {
        EXPECT_NO_THROW(renderScene(scene, nullptr, Accel::Bvh));
        return;
    }
    try {
        renderScene(scene, nullptr, Accel::Bvh);
        ADD_FAILURE() << "a truncated render returned an image";
    } catch (const std::runtime_error& e) {
        const std::string message = e.what();
        EXPECT_EQ(message.rfind("1 camera ray needed more loop iterations", 0), 0u) << message;
        // Two nodes of 2 x lights + 1 iterations at least: 16383 lights fit.
        EXPECT_NE(message.find("use at most 16383 lights"), std::string::npos) << message;
        EXPECT_EQ(message.find("max_depth"), std::string::npos) << message;
    }
}

}  // namespace
}  // namespace rt::test
