// The memory preflight as pure functions: estimates follow from the buffer
// layouts (16 B per RGBA float pixel), refusals from the given availability.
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

TEST(Preflight, ParsesMemAvailableInKibibytes) {
    const char* meminfo = "MemTotal:       24683584 kB\nMemFree:         1000 kB\nMemAvailable:   22853352 kB\n";
    EXPECT_EQ(parseMemAvailable(meminfo), 22853352ull * 1024);
    EXPECT_EQ(parseMemAvailable("MemTotal: 5 kB\n"), std::nullopt);
}

TEST(Preflight, EstimateCountsImageEncodeTilesAndScene) {
    // 4096 px rows; a 65536-pixel tile budget is 16 rows per tile, two in flight.
    MemoryEstimate e = estimateRenderMemory(sceneOfSize(4096, 2304), 65536, true);
    EXPECT_EQ(e.imageBytes, 4096ull * 2304 * 16);
    EXPECT_EQ(e.encodeBytes, 4096ull * 2304 * 12);
    EXPECT_EQ(e.tileBytes, 2ull * 16 * 4096 * 16);
    EXPECT_EQ(e.sceneBytes, sizeof(gpu::FrameParams) + sizeof(gpu::GpuSphere) + sizeof(gpu::GpuMaterial));
    EXPECT_EQ(e.hostBytes(), e.imageBytes + e.encodeBytes + e.tileBytes + e.sceneBytes);

    MemoryEstimate png = estimateRenderMemory(sceneOfSize(4096, 2304), 65536, false);
    EXPECT_EQ(png.encodeBytes, 4096ull * 2304 * 3);
}

TEST(Preflight, TilesAreWholeRowsAndAtLeastOne) {
    // A budget below one row still renders one row per tile; the default budget applies for 0.
    EXPECT_EQ(estimateRenderMemory(sceneOfSize(16384, 4), 10, true).tileBytes, 2ull * 16384 * 16);
    EXPECT_EQ(estimateRenderMemory(sceneOfSize(1024, 4096), 0, true).tileBytes,
              2ull * (vk::kDefaultTilePixels / 1024) * 1024 * 16);
}

TEST(Preflight, RefusesTheLargestImageOnASmallMachineWithTheEstimate) {
    MemoryEstimate e = estimateRenderMemory(sceneOfSize(16384, 16384), 0, true);
    // 16384^2 * (16 + 12) B = 7 GiB plus tiles.
    EXPECT_GT(e.hostBytes(), 7ull << 30);
    auto problem = checkHostMemory(e, AvailableMemory{4ull << 30, "test"});
    ASSERT_TRUE(problem);
    EXPECT_NE(problem->find("image 16384x16384 needs about 7."), std::string::npos) << *problem;
    EXPECT_NE(problem->find("4.00 GiB is available (test)"), std::string::npos) << *problem;
    EXPECT_FALSE(checkHostMemory(e, AvailableMemory{8ull << 30, "test"}));
    EXPECT_FALSE(checkHostMemory(e, std::nullopt)) << "unknown availability must not refuse";
}

TEST(Preflight, DeviceCheckUsesTheLargestHostVisibleHeap) {
    VkPhysicalDeviceMemoryProperties memory{};
    memory.memoryHeapCount = 2;
    memory.memoryHeaps[0].size = 8ull << 30;  // device-local only
    memory.memoryHeaps[1].size = 1ull << 20;
    memory.memoryTypeCount = 2;
    memory.memoryTypes[0] = {VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, 0};
    memory.memoryTypes[1] = {VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT, 1};
    MemoryEstimate e = estimateRenderMemory(sceneOfSize(1024, 1024), 65536, true);
    ASSERT_GT(e.deviceBytes(), 1ull << 20);
    auto problem = checkDeviceMemory(e, memory);
    ASSERT_TRUE(problem);
    EXPECT_NE(problem->find("largest host-visible heap has 0.00 GiB"), std::string::npos) << *problem;
    memory.memoryHeaps[1].size = 1ull << 30;
    EXPECT_FALSE(checkDeviceMemory(e, memory));
}

}  // namespace
}  // namespace rt
