// Memory a render will need, estimated before anything large is allocated, so
// that an image the machine cannot hold is refused up front (exit 2, with the
// estimate) instead of failing or swapping halfway through.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include <vulkan/vulkan.h>

#include "gpu_scene.h"

namespace rt {

struct MemoryEstimate {
    uint32_t width = 0, height = 0;
    uint64_t imageBytes = 0;   // the RGBA float image the tiles are read back into
    uint64_t encodeBytes = 0;  // the RGB copy writeImage converts to (float or 8-bit)
    uint64_t tileBytes = 0;    // both in-flight tile output buffers (host-visible)
    uint64_t sceneBytes = 0;   // the scene's storage buffers (host-visible)
    uint64_t hostBytes() const { return imageBytes + encodeBytes + tileBytes + sceneBytes; }
    uint64_t deviceBytes() const { return tileBytes + sceneBytes; }
};

// tilePixels as RenderOptions::maxTilePixels (0 = the renderer's default).
MemoryEstimate estimateRenderMemory(const GpuScene& scene, uint32_t tilePixels, bool floatOutput);

struct AvailableMemory {
    uint64_t bytes = 0;
    std::string source;  // where the number came from, for the message
};

// The "MemAvailable:" line of /proc/meminfo text, in bytes.
std::optional<uint64_t> parseMemAvailable(std::string_view meminfo);

// What this process may use: MemAvailable, lowered by a cgroup v2 memory.max
// and by $RAYTRACE_MEMORY_LIMIT_MB (a cap a user or CI job sets on purpose).
// nullopt when none of them is known.
std::optional<AvailableMemory> availableHostMemory();

// The reason to refuse, or nullopt when the estimate fits.
std::optional<std::string> checkHostMemory(const MemoryEstimate& estimate, const std::optional<AvailableMemory>& available);
std::optional<std::string> checkDeviceMemory(const MemoryEstimate& estimate,
                                             const VkPhysicalDeviceMemoryProperties& memory);

}  // namespace rt
