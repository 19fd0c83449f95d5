// Whole renders checked against properties that follow from the geometry and
// the shading model: expected colours are computed here in double precision
// from the scene definition (an independent oracle), not taken from renders.
#include <cmath>
#include <filesystem>
#include <optional>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "gpu_scene.h"
#include "gpu_test_env.h"
#include "image.h"
#include "renderer.h"
#include "scene_loader.h"

namespace rt::test {
namespace {

using dvec3 = glm::dvec3;

Image renderScene(const Scene& scene) {
    vk::RenderStats stats;
    return vk::render(gpuContext(), packScene(scene, {}), {}, stats);
}

glm::vec3 pixelColor(const Image& image, uint32_t x, uint32_t y) {
    const float* p = image.pixel(x, y);
    return {p[0], p[1], p[2]};
}

// The camera ray through the centre of pixel (i, j), as the scene format defines it.
dvec3 pixelRay(const Scene& s, uint32_t i, uint32_t j) {
    CameraBasis b = cameraBasis(s.camera, s.render.width, s.render.height);
    double sx = 2.0 * (i + 0.5) / s.render.width - 1.0;
    double sy = 1.0 - 2.0 * (j + 0.5) / s.render.height;
    return glm::normalize(dvec3(b.forward) + sx * dvec3(b.rightScaled) + sy * dvec3(b.upScaled));
}

// The pixel whose centre ray passes nearest to a world point.
glm::uvec2 pixelOf(const Scene& s, dvec3 point) {
    CameraBasis b = cameraBasis(s.camera, s.render.width, s.render.height);
    dvec3 d = point - dvec3(s.camera.eye);
    double a = glm::dot(d, dvec3(b.forward));
    double sx = glm::dot(d, dvec3(b.rightScaled)) / glm::dot(dvec3(b.rightScaled), dvec3(b.rightScaled)) / a;
    double sy = glm::dot(d, dvec3(b.upScaled)) / glm::dot(dvec3(b.upScaled), dvec3(b.upScaled)) / a;
    double i = (sx + 1.0) / 2.0 * s.render.width - 0.5;
    double j = (1.0 - sy) / 2.0 * s.render.height - 0.5;
    return {uint32_t(std::lround(i)), uint32_t(std::lround(j))};
}

std::optional<double> hitSphere(dvec3 o, dvec3 d, dvec3 c, double r) {
    dvec3 f = o - c;
    double b = glm::dot(f, d), cc = glm::dot(f, f) - r * r, disc = b * b - cc;
    if (disc < 0) return std::nullopt;
    double t = -b - std::sqrt(disc);
    return t > 0 ? std::optional<double>(t) : std::nullopt;
}

// Phong for one unoccluded point light, as the issue writes it.
dvec3 phong(const Material& m, dvec3 n, dvec3 l, dvec3 v, const PointLight& light, dvec3 ambient) {
    dvec3 result = dvec3(m.ka) * ambient;
    double nl = glm::dot(n, l);
    if (nl <= 0) return result;
    dvec3 h = glm::normalize(v + l);
    double spec = std::pow(std::max(0.0, glm::dot(n, h)), double(m.shininess));
    return result + dvec3(light.intensity) * (dvec3(m.kd) * nl + dvec3(m.ks) * spec);
}

Scene baseScene(int width = 160, int height = 120) {
    Scene s;
    s.camera.eye = {0, 0, -5};
    s.camera.lookAt = {0, 0, 0};
    s.camera.fovYDeg = 40;
    s.render.width = width;
    s.render.height = height;
    s.render.maxDepth = 5;
    s.render.background = {1, 0, 1};
    s.render.ambient = {1, 1, 1};
    return s;
}

void addFloor(Scene& s, float y, float extent, uint32_t material) {
    s.triangles.push_back({{-extent, y, -extent}, {extent, y, -extent}, {extent, y, extent}, material});
    s.triangles.push_back({{-extent, y, -extent}, {extent, y, extent}, {-extent, y, extent}, material});
}

TEST(Render, MissedPrimaryRaysAreExactlyTheBackground) {
    Scene s = baseScene();
    s.materials.push_back({"m", {0.1f, 0.1f, 0.1f}, {0.7f, 0.7f, 0.7f}});
    s.spheres.push_back({{0, 0, 0}, 0.5f, 0});
    s.lights.push_back({{0, 5, -5}, {1, 1, 1}});
    Image image = renderScene(s);
    for (auto [x, y] : {std::pair{0u, 0u}, {159u, 0u}, {0u, 119u}, {159u, 119u}}) {
        EXPECT_EQ(pixelColor(image, x, y), glm::vec3(1, 0, 1));
        EXPECT_EQ(encodeSrgb8(image.pixel(x, y)[0]), 255);
        EXPECT_EQ(encodeSrgb8(image.pixel(x, y)[1]), 0);
    }
}

TEST(Render, LitSpherePixelMatchesPhongComputedFromGeometry) {
    Scene s = baseScene();
    s.materials.push_back({"m", {0.05f, 0.1f, 0.15f}, {0.6f, 0.3f, 0.2f}, {0.5f, 0.5f, 0.5f}, 20.0f, 0.0f});
    s.spheres.push_back({{0, 0, 0}, 1.0f, 0});
    s.lights.push_back({{-3, 4, -5}, {0.9f, 0.8f, 0.7f}});
    Image image = renderScene(s);
    int checked = 0;
    for (uint32_t j = 20; j < 100; j += 7)
        for (uint32_t i = 30; i < 130; i += 9) {
            dvec3 d = pixelRay(s, i, j), o(s.camera.eye);
            auto t = hitSphere(o, d, {0, 0, 0}, 1.0);
            if (!t) continue;
            dvec3 p = o + *t * d, n = glm::normalize(p);
            dvec3 l = glm::normalize(dvec3(s.lights[0].position) - p);
            dvec3 expected = phong(s.materials[0], n, l, -d, s.lights[0], dvec3(s.render.ambient));
            glm::vec3 got = pixelColor(image, i, j);
            for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], expected[c], 2e-4) << "pixel " << i << "," << j;
            ++checked;
        }
    EXPECT_GT(checked, 40);
}

// A sphere between a point light and a floor: the floor point straight below
// (on the light-centre line) is in shadow and gets only k_a I_a; a floor point
// far from the shadow gets k_a I_a + k_d I (n·l).
TEST(Render, ShadowedFloorPointLosesExactlyTheDiffuseTerm) {
    Scene s = baseScene(200, 150);
    s.camera.eye = {0, 4, -6};
    s.camera.lookAt = {0, 0, 0};
    s.materials.push_back({"floor", {0.1f, 0.1f, 0.1f}, {0.7f, 0.6f, 0.5f}});
    s.materials.push_back({"ball", {0.1f, 0.0f, 0.0f}, {0.8f, 0.1f, 0.1f}});
    addFloor(s, 0.0f, 10.0f, 0);
    s.spheres.push_back({{0, 1.5f, 0}, 0.5f, 1});
    s.lights.push_back({{0, 4, 0}, {1, 1, 1}});
    Image image = renderScene(s);

    glm::uvec2 shadowPixel = pixelOf(s, {0, 0, 0});
    glm::vec3 shadowed = pixelColor(image, shadowPixel.x, shadowPixel.y);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(shadowed[c], 0.1f, 1e-6f);

    // A lit floor point at x = 3: recompute its exact hit from its pixel's ray.
    glm::uvec2 litPixel = pixelOf(s, {3, 0, 0});
    dvec3 d = pixelRay(s, litPixel.x, litPixel.y), o(s.camera.eye);
    dvec3 p = o + (-o.y / d.y) * d;
    dvec3 l = glm::normalize(dvec3(s.lights[0].position) - p);
    dvec3 expected = phong(s.materials[0], {0, 1, 0}, l, -d, s.lights[0], dvec3(s.render.ambient));
    glm::vec3 lit = pixelColor(image, litPixel.x, litPixel.y);
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(lit[c], expected[c], 1e-4);
        EXPECT_GT(lit[c] - shadowed[c], 0.9 * (expected[c] - 0.1));  // darker by the diffuse term
    }
}

// A perfect mirror sphere (no local shading) seen head on reflects the ray
// straight back: the centre pixel shows what lies behind the camera, weighted
// by the reflectivity — here an ambient-only red wall.
TEST(Render, MirrorSphereShowsTheReflectedObjectWeightedByReflectivity) {
    Scene s = baseScene(161, 121);
    s.render.background = {0, 0, 1};
    s.materials.push_back({"mirror", {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, 1.0f, 0.6f});
    s.materials.push_back({"wall", {0.9f, 0.1f, 0.05f}, {0, 0, 0}});
    s.spheres.push_back({{0, 0, 0}, 1.0f, 0});
    s.triangles.push_back({{-50, -50, -10}, {50, -50, -10}, {0, 80, -10}, 1});  // behind the camera
    Image image = renderScene(s);
    glm::vec3 centre = pixelColor(image, 80, 60);
    EXPECT_NEAR(centre.r, 0.6f * 0.9f, 1e-5f);
    EXPECT_NEAR(centre.g, 0.6f * 0.1f, 1e-5f);
    EXPECT_NEAR(centre.b, 0.6f * 0.05f, 1e-5f);

    // Without bounces the mirror shows only its own (black) local colour.
    s.render.maxDepth = 0;
    glm::vec3 noBounce = pixelColor(renderScene(s), 80, 60);
    EXPECT_EQ(noBounce, glm::vec3(0, 0, 0));

    // Without the wall the reflected ray escapes: reflectivity · background.
    s.render.maxDepth = 5;
    s.triangles.clear();
    glm::vec3 escaped = pixelColor(renderScene(s), 80, 60);
    EXPECT_NEAR(escaped.b, 0.6f, 1e-6f);
    EXPECT_NEAR(escaped.r, 0.0f, 1e-6f);
}

// Two parallel mirrors facing each other and a camera ray along their normal:
// every bounce adds (reflectivity^k)·k_a I_a, so depth N gives a geometric sum.
TEST(Render, ReflectionDepthAddsOneWeightedTermPerBounce) {
    Scene s = baseScene(81, 61);
    s.camera.eye = {0, 0, 0};
    s.camera.lookAt = {0, 0, 1};
    s.render.background = {0, 0, 0};
    s.materials.push_back({"mirror", {0.1f, 0.2f, 0.3f}, {0, 0, 0}, {0, 0, 0}, 1.0f, 0.5f});
    for (float z : {2.0f, -2.0f})
        s.triangles.push_back({{-100, -100, z}, {100, -100, z}, {0, 100, z}, 0});
    for (int depth : {0, 1, 3, 5}) {
        s.render.maxDepth = depth;
        glm::vec3 c = pixelColor(renderScene(s), 40, 30);
        double sum = 0;
        for (int k = 0; k <= depth; ++k) sum += std::pow(0.5, k);
        EXPECT_NEAR(c.r, 0.1 * sum, 1e-5) << "depth " << depth;
        EXPECT_NEAR(c.b, 0.3 * sum, 1e-5) << "depth " << depth;
    }
}

// An axis-aligned floor has an error bound of exactly 0 along its normal, so
// its shadow feelers start in its own plane; at every light elevation, and
// for the triangle's shared diagonal too, no floor pixel may shadow itself.
TEST(Render, AxisAlignedFloorNeverShadowsItself) {
    Scene s = baseScene(160, 90);
    s.camera.eye = {0.3f, 1.5f, -6};
    s.camera.lookAt = {0, 0, 6};
    s.materials.push_back({"floor", {0.05f, 0.05f, 0.05f}, {0.8f, 0.8f, 0.8f}});
    addFloor(s, 0.0f, 30.0f, 0);
    for (vec3 light : {vec3(0, 8, 4), vec3(10, 2, 5), vec3(-20, 0.5f, 8), vec3(3, 0.05f, 30)}) {
        s.lights = {{light, {1, 1, 1}}};
        Image image = renderScene(s);
        int floorPixels = 0, wrong = 0;
        for (uint32_t j = 0; j < 90; ++j)
            for (uint32_t i = 0; i < 160; ++i) {
                dvec3 d = pixelRay(s, i, j), o(s.camera.eye);
                if (d.y >= 0) continue;
                dvec3 p = o + (-o.y / d.y) * d;
                if (std::abs(p.x) > 29 || std::abs(p.z) > 29) continue;
                dvec3 l = glm::normalize(dvec3(light) - p);
                dvec3 expected = phong(s.materials[0], {0, 1, 0}, l, -d, s.lights[0], dvec3(s.render.ambient));
                ++floorPixels;
                wrong += std::abs(pixelColor(image, i, j).g - expected.g) > 2e-3;
            }
        EXPECT_GT(floorPixels, 3000);
        EXPECT_EQ(wrong, 0) << "light at " << light.x << "," << light.y << "," << light.z;
    }
}

// A light behind a two-sided triangle lights nothing on the camera's side.
TEST(Render, NothingIsLitFromBehind) {
    Scene s = baseScene();
    s.materials.push_back({"m", {0.2f, 0.2f, 0.2f}, {0.8f, 0.8f, 0.8f}, {0.5f, 0.5f, 0.5f}, 10.0f, 0.0f});
    s.triangles.push_back({{-5, -5, 1}, {5, -5, 1}, {0, 5, 1}, 0});
    s.lights.push_back({{0, 0, 3}, {1, 1, 1}});  // beyond the triangle
    glm::vec3 c = pixelColor(renderScene(s), 80, 60);
    EXPECT_NEAR(c.r, 0.2f, 1e-6f);
}

// Every shipped scene renders at a small size with only finite values.
TEST(Render, EveryShippedSceneRendersFinite) {
    int scenes = 0;
    for (const auto& entry : std::filesystem::recursive_directory_iterator(RT_SCENES_DIR)) {
        if (entry.path().extension() != ".json") continue;
        LoadedScene loaded = loadSceneFile(entry.path());
        loaded.scene.render.width = 96;
        loaded.scene.render.height = 54;
        Image image = renderScene(loaded.scene);
        for (float v : image.rgba) ASSERT_TRUE(std::isfinite(v)) << entry.path();
        ++scenes;
    }
    EXPECT_GE(scenes, 7);
}

}  // namespace
}  // namespace rt::test

namespace rt::test {
namespace {

// The kernel is specialized to what the scene holds: no cylinders means a
// cylinder count of 0 (the loop compiles away), no reflective material means
// depth 0 (no bounce loop), and the report says so.
TEST(Specialization, KernelHoldsOnlyWhatTheSceneHas) {
    Scene s = baseScene();
    s.materials.push_back({"matte", {0.1f, 0.1f, 0.1f}, {0.7f, 0.7f, 0.7f}});
    s.spheres.push_back({{0, 0, 0}, 1.0f, 0});
    s.lights.push_back({{0, 5, -5}, {1, 1, 1}});
    GpuScene g = packScene(s, {});
    EXPECT_EQ(g.specialization[RT_SPEC_SPHERE_COUNT], 1u);
    EXPECT_EQ(g.specialization[RT_SPEC_TRIANGLE_COUNT], 0u);
    EXPECT_EQ(g.specialization[RT_SPEC_CYLINDER_COUNT], 0u);
    EXPECT_EQ(g.specialization[RT_SPEC_MAX_DEPTH], 0u);  // max_depth 5, but nothing reflects
    std::string report = describeSpecialization(g);
    EXPECT_NE(report.find("cylinders=0"), std::string::npos) << report;
    EXPECT_NE(report.find("depth=0"), std::string::npos) << report;

    s.materials[0].reflectivity = 0.5f;
    EXPECT_EQ(packScene(s, {}).specialization[RT_SPEC_MAX_DEPTH], 5u);
}

// The general kernel (counts and depth read at run time) computes the same
// image as the one specialized to the scene.
TEST(Specialization, GeneralKernelRendersTheSamePixels) {
    LoadedScene loaded = loadSceneFile(std::string(RT_SCENES_DIR) + "/showcase.json");
    loaded.scene.render.width = 120;
    loaded.scene.render.height = 68;
    PackOptions general;
    general.specialize = false;
    vk::RenderStats stats;
    Image a = vk::render(gpuContext(), packScene(loaded.scene, {}), {}, stats);
    Image b = vk::render(gpuContext(), packScene(loaded.scene, general), {}, stats);
    ASSERT_EQ(a.rgba.size(), b.rgba.size());
    size_t differing = 0;
    for (size_t i = 0; i < a.rgba.size(); ++i) differing += a.rgba[i] != b.rgba[i];
    EXPECT_EQ(differing, 0u);
}

}  // namespace
}  // namespace rt::test
