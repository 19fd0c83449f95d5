// Anti-aliasing (issue 13) against its definition: the N x N pixel is the
// mean of the N-times larger image's block, computed here from a render of
// that larger image; the adaptive render gives exactly the pixels that differ
// from a neighbour (found here from the first pass) the N x N value and
// every other pixel its centre ray, wherever the region and tile edges fall.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "antialias.h"
#include "gpu_scene.h"
#include "gpu_test_env.h"
#include "image.h"
#include "renderer.h"
#include "scene_loader.h"

namespace rt::test {
namespace {

// Edges of every kind: sphere silhouettes, a shadow, a mirror, a glass sphere.
Scene edgyScene(int width, int height) {
    Scene s = parseScene(R"({"version": 1,
      "camera": {"eye": [0, 1.5, -6], "look_at": [0, 0.6, 0], "fov_y_deg": 45},
      "render": {"max_depth": 4, "background": [0.3, 0.5, 0.9]},
      "lights": [{"type": "point", "position": [3, 6, -4], "intensity": [0.9, 0.9, 0.9]}],
      "materials": {"floor": {"kd": [0.8, 0.3, 0.2]}, "mirror": {"kd": [0.1, 0.1, 0.1], "reflectivity": 0.8},
                    "glass": {"kd": [0, 0, 0], "ka": [0, 0, 0], "ks": [0.6, 0.6, 0.6], "shininess": 80,
                              "reflectivity": 0.1, "transparency": 0.85, "ior": 1.45}},
      "objects": [
        {"type": "triangle", "vertices": [[-5, 0, -5], [5, 0, 7], [5, 0, -5]], "material": "floor"},
        {"type": "triangle", "vertices": [[-5, 0, -5], [-5, 0, 7], [5, 0, 7]], "material": "floor"},
        {"type": "sphere", "center": [-1.2, 0.9, 0.5], "radius": 0.9, "material": "mirror"},
        {"type": "sphere", "center": [1.1, 0.8, -0.6], "radius": 0.8, "material": "glass"}]})",
                         "edgy.json", ".")
                  .scene;
    s.render.width = width;
    s.render.height = height;
    return s;
}

Image renderWith(const Scene& scene, vk::Sampling sampling, vk::RenderOptions options = {},
                 vk::RenderStats* statsOut = nullptr) {
    PackOptions pack;
    pack.countRays = true;
    vk::RenderStats stats;
    Image image = vk::renderSampled(gpuContext(), packScene(scene, pack), options, sampling, stats);
    if (statsOut) *statsOut = stats;
    return image;
}

constexpr int kWidth = 64, kHeight = 40;

// Channel c of the mean of the n x n block of `large` that pixel (x, y) covers, in double.
double blockMean(const Image& large, uint32_t n, uint32_t x, uint32_t y, int c) {
    double sum = 0;
    for (uint32_t b = 0; b < n; ++b)
        for (uint32_t a = 0; a < n; ++a) sum += large.pixel(n * x + a, n * y + b)[c];
    return sum / (n * n);
}

TEST(AntiAliasing, PixelIsTheMeanOfTheLargerImagesBlock) {
    for (uint32_t n : {2u, 3u}) {
        Image large = renderWith(edgyScene(kWidth * int(n), kHeight * int(n)), {1, {}});
        vk::RenderStats stats;
        Image sampled = renderWith(edgyScene(kWidth, kHeight), {n, {}}, {}, &stats);
        for (uint32_t y = 0; y < kHeight; ++y)
            for (uint32_t x = 0; x < kWidth; ++x)
                for (int c = 0; c < 3; ++c)
                    ASSERT_NEAR(sampled.pixel(x, y)[c], blockMean(large, n, x, y, c), 1e-5)
                        << "N " << n << " pixel " << x << "," << y;
        EXPECT_EQ(stats.primaryRays, uint64_t(kWidth) * kHeight * n * n);
        EXPECT_EQ(stats.supersampledPixels, uint64_t(kWidth) * kHeight);
    }
}

TEST(AntiAliasing, SixteenBySixteenSamplesOfTheGlassSceneOnBothPaths) {
    // 256 ray trees per pixel through 130 primitives: far more loop iterations
    // than llvmpipe runs in one invocation (65535 for all its loops together,
    // after which every loop stops silently), so each sample needs its own.
    for (Accel accel : {Accel::None, Accel::Bvh}) {
        Scene scene = loadSceneFile(std::string(RT_SCENES_DIR) + "/whitted1980.json").scene;
        const uint32_t n = 16, w = 12, h = 8;
        PackOptions pack;
        pack.accel = accel;
        scene.render.width = int(w * n);
        scene.render.height = int(h * n);
        vk::RenderStats stats;
        Image large = vk::renderSampled(gpuContext(), packScene(scene, pack), {}, {1, {}}, stats);
        scene.render.width = int(w);
        scene.render.height = int(h);
        Image sampled = vk::renderSampled(gpuContext(), packScene(scene, pack), {}, {n, {}}, stats);
        for (uint32_t y = 0; y < h; ++y)
            for (uint32_t x = 0; x < w; ++x)
                for (int c = 0; c < 3; ++c)
                    ASSERT_NEAR(sampled.pixel(x, y)[c], blockMean(large, n, x, y, c), 1e-5)
                        << (accel == Accel::Bvh ? "bvh" : "flat") << " pixel " << x << "," << y;
    }
}

// The pixels whose centre colour differs from a 4-neighbour's by more than t in a channel.
std::vector<bool> edgesOf(const Image& centre, float t) {
    std::vector<bool> edge(size_t(centre.width) * centre.height, false);
    auto differs = [&](uint32_t x, uint32_t y, uint32_t u, uint32_t v) {
        for (int c = 0; c < 3; ++c)
            if (std::abs(centre.pixel(x, y)[c] - centre.pixel(u, v)[c]) > t) return true;
        return false;
    };
    for (uint32_t y = 0; y < centre.height; ++y)
        for (uint32_t x = 0; x < centre.width; ++x)
            edge[y * centre.width + x] = (x > 0 && differs(x, y, x - 1, y)) ||
                                         (x + 1 < centre.width && differs(x, y, x + 1, y)) ||
                                         (y > 0 && differs(x, y, x, y - 1)) ||
                                         (y + 1 < centre.height && differs(x, y, x, y + 1));
    return edge;
}

TEST(AntiAliasing, AdaptiveGivesEdgePixelsExactlyTheFullValueAndOthersTheirCentre) {
    const Scene scene = edgyScene(kWidth, kHeight);
    const Image centre = renderWith(scene, {1, {}});
    const Image full = renderWith(scene, {4, {}});
    for (float t : {0.0f, 0.05f, 0.3f}) {
        vk::RenderStats stats;
        const Image adaptive = renderWith(scene, {4, t}, {}, &stats);
        std::vector<bool> edge = edgesOf(centre, t);
        uint64_t edges = 0;
        for (uint32_t y = 0; y < kHeight; ++y)
            for (uint32_t x = 0; x < kWidth; ++x) {
                bool e = edge[y * kWidth + x];
                edges += e;
                const Image& expected = e ? full : centre;
                for (int c = 0; c < 4; ++c)
                    ASSERT_EQ(adaptive.pixel(x, y)[c], expected.pixel(x, y)[c])
                        << "t " << t << " pixel " << x << "," << y << (e ? " (edge)" : "");
            }
        EXPECT_GT(edges, 0u);
        EXPECT_LT(edges, uint64_t(kWidth) * kHeight);
        EXPECT_EQ(stats.supersampledPixels, edges);
        EXPECT_EQ(stats.primaryRays, uint64_t(kWidth) * kHeight + 16 * edges);
    }
}

TEST(AntiAliasing, RegionsAndTilesGiveTheWholeImagesPixels) {
    const Scene scene = edgyScene(kWidth, kHeight);
    const vk::Sampling adaptive{3, 0.02f};
    const Image whole = renderWith(scene, adaptive);
    // A region in the middle (its neighbours outside it), and tiles of a few rows.
    vk::RenderOptions region;
    region.region = {13, 7, 45, 29};
    const Image part = renderWith(scene, adaptive, region);
    for (uint32_t y = 0; y < part.height; ++y)
        for (uint32_t x = 0; x < part.width; ++x)
            for (int c = 0; c < 4; ++c)
                ASSERT_EQ(part.pixel(x, y)[c], whole.pixel(x + 13, y + 7)[c]) << x << "," << y;
    vk::RenderOptions tiled;
    tiled.maxTilePixels = 3 * kWidth;  // 3 rows per first-pass tile, 21 listed pixels per second-pass tile
    vk::RenderStats stats;
    const Image tiles = renderWith(scene, adaptive, tiled, &stats);
    EXPECT_GT(stats.tiles, 10u);
    EXPECT_EQ(tiles.rgba, whole.rgba);
}

}  // namespace
}  // namespace rt::test
