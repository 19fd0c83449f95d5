// The host memory preflight as pure functions: estimates follow from the
// buffer plan and the image layouts (16 B per RGBA float pixel), refusals from
// the given availability.
#include <gtest/gtest.h>

#include "preflight.h"
#include "renderer.h"

namespace rt {
namespace {

GpuScene sceneOfSize(uint32_t width, uint32_t height) {
    GpuScene scene;
    scene.width = width;
    scene.height = height;
    scene.spheres.resize(1);
    scene.materials.resize(1);
    return scene;
}

BufferPlan wholeImagePlan(const GpuScene& scene, uint32_t tilePixels) {
    return planBuffers(scene, scene.width, scene.height, tilePixels, kUnlimitedDevice);
}

TEST(Preflight, ParsesMemAvailableInKibibytes) {
    const char* meminfo = "MemTotal:       24683584 kB\nMemFree:         1000 kB\nMemAvailable:   22853352 kB\n";
    EXPECT_EQ(parseMemAvailable(meminfo), 22853352ull * 1024);
    EXPECT_EQ(parseMemAvailable("MemTotal: 5 kB\n"), std::nullopt);
}

// A group at 7.9 of its 8 GiB, 6 GiB of that inactive page cache (a build's
// objects): 6.1 GiB are there to take, not 0.1.
TEST(Preflight, CgroupHeadroomCountsInactivePageCacheAsFree) {
    const uint64_t gib = 1ull << 30;
    const std::string stat = "anon 1073741824\nfile 6979321856\nactive_file 536870912\ninactive_file " +
                             std::to_string(6 * gib) + "\nslab 1000\n";
    EXPECT_EQ(cgroupHeadroomOf(std::to_string(8 * gib) + "\n", std::to_string(8 * gib - gib / 10) + "\n", stat),
              8 * gib - (8 * gib - gib / 10 - 6 * gib));
    EXPECT_EQ(cgroupHeadroomOf(std::to_string(8 * gib) + "\n", std::to_string(3 * gib) + "\n", ""), 5 * gib);
    EXPECT_EQ(cgroupHeadroomOf("max\n", "12345\n", stat), std::nullopt);
    // Over its limit (the kernel lets current pass max briefly): no headroom, not a wrap.
    EXPECT_EQ(cgroupHeadroomOf("1000\n", "2000\n", "inactive_file 10\n"), 0u);
}

TEST(Preflight, EstimateCountsImageEncodeAndEveryPlannedBuffer) {
    GpuScene scene = sceneOfSize(4096, 2304);
    BufferPlan plan = wholeImagePlan(scene, 65536);
    MemoryEstimate e = estimateRenderMemory(plan, true, false);
    EXPECT_EQ(e.imageBytes, 4096ull * 2304 * 16);
    EXPECT_EQ(e.encodeBytes, 4096ull * 2304 * 12);
    // 16 rows of 4096 RGBA float pixels, two tiles in flight, plus each tile's
    // counters, one-vec4 AOV stand-in and one-entry pixel list; the scene arrays as packed.
    EXPECT_EQ(plan.tileBytes, 2 * (16ull * 4096 * 16 + sizeof(gpu::RayCounters) + 16 + sizeof(uint32_t)));
    EXPECT_EQ(e.bufferBytes, plan.sceneBytes + plan.tileBytes);
    EXPECT_EQ(e.hostBytes(), e.imageBytes + e.encodeBytes + e.bufferBytes);

    EXPECT_EQ(estimateRenderMemory(plan, false, false).encodeBytes, 4096ull * 2304 * 3);
}

TEST(Preflight, AovsAddTheirImagesAndFloatChannels) {
    GpuScene scene = sceneOfSize(1000, 1000);
    scene.specialization[RT_SPEC_WRITE_AOVS] = 1;
    MemoryEstimate e = estimateRenderMemory(wholeImagePlan(scene, 0), false, true);
    // Colour, normal+depth and albedo RGBA float; 8-bit RGB plus Z, N.XYZ, albedo.RGB as float32.
    EXPECT_EQ(e.imageBytes, 1000ull * 1000 * 16 * 3);
    EXPECT_EQ(e.encodeBytes, 1000ull * 1000 * (3 + 7 * 4));
}

TEST(Preflight, EstimateCoversTheRenderedWindowOnly) {
    GpuScene scene = sceneOfSize(16384, 16384);
    BufferPlan plan = planBuffers(scene, 100, 50, 0, kUnlimitedDevice);
    EXPECT_EQ(estimateRenderMemory(plan, true, false).imageBytes, 100ull * 50 * 16);
}

TEST(Preflight, RefusesTheLargestImageOnASmallMachineWithTheEstimate) {
    MemoryEstimate e = estimateRenderMemory(wholeImagePlan(sceneOfSize(16384, 16384), 0), true, false);
    // 16384^2 * (16 + 12) B = 7 GiB plus tiles.
    EXPECT_GT(e.hostBytes(), 7ull << 30);
    std::string problem;
    try {
        checkHostMemory(e, AvailableMemory{4ull << 30, "test"});
    } catch (const InputError& refused) {
        problem = refused.what();
    }
    ASSERT_FALSE(problem.empty()) << "7 GiB must not fit in 4 GiB";
    EXPECT_NE(problem.find("image 16384x16384 needs about 7."), std::string::npos) << problem;
    EXPECT_NE(problem.find("4.00 GiB is available (test)"), std::string::npos) << problem;
    EXPECT_NO_THROW(checkHostMemory(e, AvailableMemory{8ull << 30, "test"}));
    EXPECT_NO_THROW(checkHostMemory(e, std::nullopt)) << "unknown availability must not refuse";
}

TEST(Preflight, DeviceLimitsUseTheLargestHostVisibleHeap) {
    VkPhysicalDeviceMemoryProperties memory{};
    memory.memoryHeapCount = 2;
    memory.memoryHeaps[0].size = 8ull << 30;  // device-local only
    memory.memoryHeaps[1].size = 1ull << 20;
    memory.memoryTypeCount = 2;
    memory.memoryTypes[0] = {VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, 0};
    memory.memoryTypes[1] = {VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT, 1};
    EXPECT_EQ(vk::largestHostVisibleHeap(memory), 1ull << 20);
    memory.memoryTypes[0].propertyFlags |= VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT;
    EXPECT_EQ(vk::largestHostVisibleHeap(memory), 8ull << 30);
}

}  // namespace
}  // namespace rt
