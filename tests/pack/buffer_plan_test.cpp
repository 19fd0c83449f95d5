// The buffer plan with fake device limits, most far below any real device's:
// every binding gets one buffer of the size its layout implies, tiles are whole
// rows that every per-tile binding can hold, and whatever cannot fit is refused
// with the buffer, its size and the limit named.
#include <set>

#include <gtest/gtest.h>

#include "buffer_plan.h"

namespace rt {
namespace {

constexpr uint64_t kMiB = 1ull << 20;

// The scene arrays are texel buffers of 16-byte texels: their texel limit is
// set to give them the same bytes.
DeviceLimits limitsOf(uint64_t storageRange, uint64_t allocation = UINT64_MAX, uint64_t heap = UINT64_MAX) {
    return DeviceLimits{storageRange, 65536, allocation, heap, storageRange / 16};
}

// lavapipe on Debian 12 (Mesa 22.3): 128 MiB storage range, 64 KiB uniform
// range, 128 M texels per texel buffer.
const DeviceLimits kLavapipe = DeviceLimits{128 * kMiB, 65536, 1ull << 31, 16ull << 30, 128 * kMiB};

GpuScene sceneOfSize(uint32_t width, uint32_t height, bool aovs = false) {
    GpuScene scene;
    scene.width = width;
    scene.height = height;
    scene.spheres.resize(2);
    scene.materials.resize(1);
    scene.lights.resize(1);
    scene.specialization[RT_SPEC_WRITE_AOVS] = aovs ? 1 : 0;
    return scene;
}

BufferPlan wholeImage(const GpuScene& scene, uint32_t tilePixels, const DeviceLimits& limits) {
    return planBuffers(scene, scene.width, scene.height, tilePixels, limits);
}

const PlannedBuffer& bufferAt(const BufferPlan& plan, uint32_t binding) {
    for (const PlannedBuffer& b : plan.buffers)
        if (b.binding == binding) return b;
    throw std::out_of_range("no buffer for binding " + std::to_string(binding));
}

bool mentions(const std::optional<std::string>& problem, const std::string& text) {
    return problem && problem->find(text) != std::string::npos;
}

TEST(BufferPlan, EveryBindingGetsExactlyOneBuffer) {
    for (bool aovs : {false, true}) {
        BufferPlan plan = wholeImage(sceneOfSize(64, 48, aovs), 0, kLavapipe);
        std::multiset<uint32_t> bindings;
        for (const PlannedBuffer& b : plan.buffers) bindings.insert(b.binding);
        EXPECT_EQ(bindings.size(), size_t(RT_BINDING_COUNT));
        for (uint32_t binding = 0; binding < RT_BINDING_COUNT; ++binding)
            EXPECT_EQ(bindings.count(binding), 1u) << "binding " << binding << " aovs " << aovs;
        EXPECT_FALSE(plan.problem) << *plan.problem;
    }
}

TEST(BufferPlan, SceneArraysCarryTheirBytesAndEmptyOnesOneElement) {
    GpuScene scene = sceneOfSize(64, 48);
    scene.triangles.resize(3);
    BufferPlan plan = wholeImage(scene, 0, kLavapipe);
    const PlannedBuffer& triangles = bufferAt(plan, RT_BINDING_TRIANGLES);
    EXPECT_STREQ(triangles.name, "triangles");
    EXPECT_EQ(triangles.bytes, 3u * 64);
    EXPECT_EQ(triangles.contents.data(), reinterpret_cast<const std::byte*>(scene.triangles.data()));
    EXPECT_EQ(triangles.contents.size(), 3u * 64);
    // No cylinders: Vulkan has no empty buffers, so one 48-byte element with nothing to copy.
    const PlannedBuffer& cylinders = bufferAt(plan, RT_BINDING_CYLINDERS);
    EXPECT_EQ(cylinders.bytes, 48u);
    EXPECT_TRUE(cylinders.contents.empty());
    const PlannedBuffer& frame = bufferAt(plan, RT_BINDING_FRAME);
    EXPECT_EQ(frame.kind, BufferKind::Uniform);
    EXPECT_EQ(frame.bytes, sizeof(gpu::FrameParams));
    uint64_t sceneBytes = 0;
    for (const PlannedBuffer& b : plan.buffers)
        if (!b.perTile) sceneBytes += b.bytes;
    EXPECT_EQ(plan.sceneBytes, sceneBytes);
}

TEST(BufferPlan, TilesAreWholeRowsWithinTheBudget) {
    GpuScene scene = sceneOfSize(4096, 2304);
    BufferPlan plan = wholeImage(scene, 65536, kLavapipe);
    EXPECT_EQ(plan.tileRows, 16u);  // 65536 / 4096
    EXPECT_EQ(plan.tileCount, 144u);
    EXPECT_EQ(bufferAt(plan, RT_BINDING_OUTPUT).bytes, 16u * 4096 * 16);
    // A budget below one row still renders a row; 0 is the default budget.
    EXPECT_EQ(wholeImage(scene, 1, kLavapipe).tileRows, 1u);
    EXPECT_EQ(wholeImage(scene, 0, kLavapipe).tileRows, kDefaultTilePixels / 4096);
    // A budget beyond the image is one tile of the whole height.
    EXPECT_EQ(wholeImage(sceneOfSize(100, 10), 1u << 28, kLavapipe).tileCount, 1u);
    EXPECT_EQ(wholeImage(sceneOfSize(100, 10), 1u << 28, kLavapipe).tileRows, 10u);
}

TEST(BufferPlan, TilesFollowTheRenderedWindowNotTheImage) {
    BufferPlan plan = planBuffers(sceneOfSize(4096, 2304), 1000, 50, 20000, kLavapipe);
    EXPECT_EQ(plan.tileRows, 20u);
    EXPECT_EQ(plan.tileCount, 3u);
    EXPECT_EQ(bufferAt(plan, RT_BINDING_OUTPUT).bytes, 20u * 1000 * 16);
}

TEST(BufferPlan, EveryPerTileBindingFitsTheStorageRange) {
    // 1024 px rows: 16 KiB of colour and 32 KiB of AOVs each; a 1 MiB range
    // holds 64 colour rows but only 32 AOV rows.
    const DeviceLimits tiny = limitsOf(kMiB);
    EXPECT_EQ(wholeImage(sceneOfSize(1024, 1024), 1u << 28, tiny).tileRows, 64u);
    BufferPlan aovs = wholeImage(sceneOfSize(1024, 1024, true), 1u << 28, tiny);
    EXPECT_EQ(aovs.tileRows, 32u);
    EXPECT_EQ(bufferAt(aovs, RT_BINDING_AOVS).bytes, kMiB);
    for (const PlannedBuffer& b : aovs.buffers) EXPECT_LE(b.bytes, kMiB) << b.name;
    EXPECT_FALSE(aovs.problem) << *aovs.problem;
}

TEST(BufferPlan, TheIssuesAovRenderFitsLavapipesRange) {
    // --tile-pixels 268435456 --aov depth at 4096x2304 once bound a 256 MiB AOV
    // buffer on a 128 MiB range: 4096 px * 32 B = 128 KiB per row, 1024 rows.
    BufferPlan plan = wholeImage(sceneOfSize(4096, 2304, true), 1u << 28, kLavapipe);
    EXPECT_EQ(plan.tileRows, 1024u);
    EXPECT_EQ(plan.tileCount, 3u);
    EXPECT_EQ(bufferAt(plan, RT_BINDING_AOVS).bytes, 128 * kMiB);
    EXPECT_EQ(bufferAt(plan, RT_BINDING_OUTPUT).bytes, 64 * kMiB);
}

TEST(BufferPlan, TheAllocationLimitBoundsTilesToo) {
    BufferPlan plan = wholeImage(sceneOfSize(1024, 1024, true), 1u << 28, limitsOf(1ull << 30, kMiB / 2));
    EXPECT_EQ(plan.tileRows, 16u);  // 512 KiB / 32 KiB per AOV row
}

TEST(BufferPlan, ASceneArrayBeyondTheRangeIsRefusedNamingArraySizeAndLimit) {
    GpuScene scene = sceneOfSize(64, 48);
    scene.triangles.resize(16);  // 16 * 64 B = 1024 B: exactly the range
    EXPECT_FALSE(wholeImage(scene, 0, limitsOf(1024)).problem);
    scene.triangles.resize(17);
    BufferPlan plan = wholeImage(scene, 0, limitsOf(1024));
    ASSERT_TRUE(plan.problem);
    EXPECT_TRUE(mentions(plan.problem, "scene array triangles (17 x 64 B) needs 0.00 MiB (1088 bytes)")) << *plan.problem;
    EXPECT_TRUE(mentions(plan.problem,
                         "maxTexelBufferElements (64 texels of 16 B) is 0.00 MiB (1024 bytes), room for 16 triangles"))
        << *plan.problem;
}

TEST(BufferPlan, TheAllocationLimitIsNamedWhenItIsTheSmallerOne) {
    GpuScene scene = sceneOfSize(64, 48);
    scene.bvh4Quantized.resize(175);  // 11200 B
    BufferPlan plan = wholeImage(scene, 0, limitsOf(1ull << 20, 4096));
    EXPECT_TRUE(mentions(plan.problem, "scene array BVH nodes (175 x 64 B) needs")) << plan.problem.value_or("no problem");
    EXPECT_TRUE(mentions(plan.problem, "maxMemoryAllocationSize is 0.00 MiB (4096 bytes)")) << *plan.problem;
}

TEST(BufferPlan, TheFrameIsCheckedAgainstTheUniformRange) {
    DeviceLimits limits = kLavapipe;
    limits.maxUniformBufferRange = 64;
    BufferPlan plan = wholeImage(sceneOfSize(64, 48), 0, limits);
    EXPECT_TRUE(mentions(plan.problem, "scene array frame parameters (1 x 176 B) needs")) << plan.problem.value_or("no problem");
    EXPECT_TRUE(mentions(plan.problem, "maxUniformBufferRange is")) << *plan.problem;
}

TEST(BufferPlan, ARowWiderThanTheRangeIsRefused) {
    BufferPlan plan = wholeImage(sceneOfSize(100, 10), 0, limitsOf(1000));
    EXPECT_TRUE(mentions(plan.problem, "one row of 100 pixels needs 0.00 MiB (1600 bytes) of tile output"))
        << plan.problem.value_or("no problem");
    BufferPlan aovs = wholeImage(sceneOfSize(50, 10, true), 0, limitsOf(1000));
    EXPECT_TRUE(mentions(aovs.problem, "one row of 50 pixels needs 0.00 MiB (1600 bytes) of tile AOVs"))
        << aovs.problem.value_or("no problem");
}

TEST(BufferPlan, AllBuffersMustFitTheHostVisibleHeap) {
    // 64 rows of 1024 px: 1 MiB of colour per tile, two in flight.
    GpuScene scene = sceneOfSize(1024, 1024);
    BufferPlan plan = wholeImage(scene, 65536, limitsOf(1ull << 30, UINT64_MAX, 2 * kMiB));
    EXPECT_EQ(plan.tileBytes, 2 * (kMiB + sizeof(gpu::RayCounters) + 16 + sizeof(uint32_t)));
    EXPECT_TRUE(mentions(plan.problem, "largest host-visible heap has 2.00 MiB")) << plan.problem.value_or("no problem");
    EXPECT_FALSE(wholeImage(scene, 65536, limitsOf(1ull << 30, UINT64_MAX, 3 * kMiB)).problem);
}

// A width x height scene of `spheres` spheres and `lights` lights on the flat
// path (no BVH) at `maxDepth`, and a device that stops loops as Mesa 22.3's
// llvmpipe does.
GpuScene flatLoopScene(uint32_t width, uint32_t height, size_t spheres, size_t lights, uint32_t maxDepth) {
    GpuScene scene = sceneOfSize(width, height);
    scene.spheres.resize(spheres);
    scene.lights.resize(lights);
    scene.specialization[RT_SPEC_USE_BVH] = 0;
    scene.specialization[RT_SPEC_MAX_DEPTH] = maxDepth;
    return scene;
}
const DeviceLimits kLoopLimited = [] {
    DeviceLimits limits = kLavapipe;
    limits.maxLoopIterations = kLlvmpipeLoopIterations;
    return limits;
}();

TEST(BufferPlan, FlatLoopBeyondTheDevicesLoopLimitIsRefused) {
    // 40 000 spheres and one light, max_depth 5, no BVH: 6 nodes x (40 000 x 2 + 2).
    GpuScene scene = flatLoopScene(64, 48, 40000, 1, 5);
    EXPECT_EQ(flatLoopIterations(scene), 6u * (40000 * 2 + 2));
    BufferPlan plan = wholeImage(scene, 0, kLoopLimited);
    EXPECT_TRUE(mentions(plan.problem, "needs up to 480012 loop iterations per camera ray")) << plan.problem.value_or("none");
    EXPECT_TRUE(mentions(plan.problem, "--accel bvh")) << *plan.problem;
    EXPECT_FALSE(wholeImage(scene, 0, kLavapipe).problem) << "a device without the limit renders it";
    // A transmitting material makes the tree binary: 2^(5+1) - 1 nodes.
    scene.specialization[RT_SPEC_TRANSPARENT] = 1;
    scene.spheres.resize(100);
    EXPECT_EQ(flatLoopIterations(scene), 63u * (100 * 2 + 2));
    scene.specialization[RT_SPEC_USE_BVH] = 1;
    EXPECT_EQ(flatLoopIterations(scene), 0u);
}

TEST(BufferPlan, LoopBoundsSaturateInsteadOfWrapping) {
    // A branching tree at max_depth 64 has 2^65 - 1 nodes; 31cd6c6 printed 18446744073709551612.
    GpuScene scene = flatLoopScene(64, 48, 100, 1, 64);
    scene.specialization[RT_SPEC_TRANSPARENT] = 1;
    EXPECT_EQ(flatLoopIterations(scene), UINT64_MAX);
    const BufferPlan plan = wholeImage(scene, 0, kLoopLimited);
    EXPECT_TRUE(mentions(plan.problem, "needs up to more than 2^64 loop iterations")) << plan.problem.value_or("none");
    // 100 spheres, one light: 202 per node, so 324 nodes fit: a depth of 7 (255 nodes).
    EXPECT_TRUE(mentions(plan.problem, "lower max_depth to 7 (--max-depth)")) << *plan.problem;
    EXPECT_TRUE(mentions(plan.problem, "render.min_weight")) << *plan.problem;
}

TEST(BufferPlan, LoopLimitAdviceNamesOnlyWhatWouldHelp) {
    // 50 000 lights, one sphere, max_depth 1: even a BVH needs 2 x (2 x 50 000 + 1)
    // iterations, and depth 0 still 100 001. Only fewer lights help: 2 nodes x
    // (2L + 1) <= 65535 with the BVH, 2 x (1 + L + L + 1) on the flat path.
    GpuScene scene = flatLoopScene(1, 1, 1, 50000, 1);
    const BufferPlan plan = wholeImage(scene, 0, kLoopLimited);
    ASSERT_TRUE(plan.problem);
    EXPECT_FALSE(mentions(plan.problem, "BVH")) << *plan.problem;
    EXPECT_FALSE(mentions(plan.problem, "max_depth")) << *plan.problem;
    EXPECT_TRUE(mentions(plan.problem, "use at most 16382 lights")) << *plan.problem;
    scene.specialization[RT_SPEC_USE_BVH] = 1;
    EXPECT_EQ(loopLimitAdvice(scene, kLlvmpipeLoopIterations), "use at most 16383 lights");
    // 40 000 spheres and one light, flat: the BVH fits; depth 0 or no light (80 002 each) would not.
    scene.lights.resize(1);
    scene.spheres.resize(40000);
    scene.specialization[RT_SPEC_USE_BVH] = 0;
    EXPECT_EQ(loopLimitAdvice(scene, kLlvmpipeLoopIterations), "use the BVH (--accel bvh or auto)");
}

TEST(BufferPlan, UnlimitedDeviceBoundsEveryDevicesPlan) {
    GpuScene scene = sceneOfSize(4096, 2304, true);
    BufferPlan unlimited = wholeImage(scene, 1u << 28, kUnlimitedDevice);
    BufferPlan lavapipe = wholeImage(scene, 1u << 28, kLavapipe);
    EXPECT_EQ(unlimited.tileRows, 2304u);
    EXPECT_GE(unlimited.deviceBytes(), lavapipe.deviceBytes());
    EXPECT_FALSE(unlimited.problem);
}

}  // namespace
}  // namespace rt
