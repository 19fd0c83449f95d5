// Renders do not depend on where a scene sits: the host packs it relative to
// the eye (eyeRelative), so a scene moved far from the world's origin gives
// the kernel what the unmoved scene gives it. The scene's coordinates are
// multiples of 1/64 and the moves powers of two up to 2^14, so every moved
// coordinate is exact in float and the geometry is the same up to the move:
// by translation invariance the images must be identical, bit for bit. In
// world coordinates the kernel's float arithmetic errs in proportion to the
// coordinates' size, ~2^14 times more at 16384 than near 1.
#include <cstring>
#include <vector>

#include <gtest/gtest.h>

#include "gpu_scene.h"
#include "gpu_test_env.h"
#include "image.h"
#include "renderer.h"

namespace rt::test {
namespace {

// Spheres, triangles, a capped cylinder, a mirror and two lights, moved by `by`.
Scene dyadicScene(glm::vec3 by) {
    Scene s;
    s.render.width = 96;
    s.render.height = 64;
    s.render.maxDepth = 3;
    s.camera.eye = glm::vec3(1.5f, 2.25f, -6.0f) + by;
    s.camera.lookAt = glm::vec3(0.5f, 0.75f, 0.0f) + by;
    Material matte;
    matte.kd = {0.6f, 0.5f, 0.4f};
    matte.ks = {0.3f, 0.3f, 0.3f};
    Material mirror;
    mirror.reflectivity = 0.75f;
    s.materials = {matte, mirror};
    s.lights = {{glm::vec3(-4.0f, 6.0f, -3.0f) + by, {0.75f, 0.75f, 0.75f}},
                {glm::vec3(3.0f, 2.5f, -2.0f) + by, {0.5f, 0.5f, 0.5f}}};
    s.spheres = {{glm::vec3(0.0f, 1.0f, 0.0f) + by, 1.0f, 0}, {glm::vec3(2.25f, 0.5f, 1.5f) + by, 0.5f, 1}};
    s.triangles = {{glm::vec3(-8, 0, -8) + by, glm::vec3(8, 0, -8) + by, glm::vec3(8, 0, 8) + by, 0},
                   {glm::vec3(-8, 0, -8) + by, glm::vec3(8, 0, 8) + by, glm::vec3(-8, 0, 8) + by, 0},
                   {glm::vec3(-3, 0, 4) + by, glm::vec3(3, 0, 4) + by, glm::vec3(0, 3.5f, 4) + by, 1}};
    s.cylinders = {{glm::vec3(-2.0f, 0.0f, 1.0f) + by, glm::vec3(-2.0f, 1.75f, 1.25f) + by, 0.375f, true, 0}};
    return s;
}

const glm::vec3 kMoves[] = {{16384.0f, 0.0f, 0.0f}, {-8192.0f, 4096.0f, 16384.0f}, {0.0f, -2048.0f, 1024.0f}};

template <class T>
bool sameBytes(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

TEST(EyeRelative, AMovedScenePacksToTheSameArrays) {
    const GpuScene home = packScene(dyadicScene({0, 0, 0}), {.accel = Accel::Bvh});
    for (glm::vec3 by : kMoves) {
        const GpuScene moved = packScene(dyadicScene(by), {.accel = Accel::Bvh});
        EXPECT_EQ(std::memcmp(&home.frame, &moved.frame, sizeof(home.frame)), 0) << "frame, moved by " << by.x;
        EXPECT_TRUE(sameBytes(home.spheres, moved.spheres)) << by.x;
        EXPECT_TRUE(sameBytes(home.triangles, moved.triangles)) << by.x;
        EXPECT_TRUE(sameBytes(home.cylinders, moved.cylinders)) << by.x;
        EXPECT_TRUE(sameBytes(home.lights, moved.lights)) << by.x;
        EXPECT_TRUE(sameBytes(home.bvh4Quantized, moved.bvh4Quantized)) << by.x;
        EXPECT_TRUE(sameBytes(home.bvhLeaves, moved.bvhLeaves)) << by.x;
    }
}

TEST(EyeRelative, AMovedSceneRendersTheSameImage) {
    for (Accel accel : {Accel::None, Accel::Bvh}) {
        vk::RenderStats stats;
        const Image home = vk::render(gpuContext(), packScene(dyadicScene({0, 0, 0}), {.accel = accel}), {}, stats);
        for (glm::vec3 by : kMoves) {
            const Image moved = vk::render(gpuContext(), packScene(dyadicScene(by), {.accel = accel}), {}, stats);
            ASSERT_EQ(home.rgba.size(), moved.rgba.size());
            size_t differing = 0;
            for (size_t i = 0; i < home.rgba.size(); ++i) differing += home.rgba[i] != moved.rgba[i];
            EXPECT_EQ(differing, 0u) << "channels differing, moved by (" << by.x << ", " << by.y << ", " << by.z
                                     << "), accel " << (accel == Accel::Bvh ? "bvh" : "none");
        }
    }
}

}  // namespace
}  // namespace rt::test
