// Renders a packed scene on a Vulkan context: the buffer plan's buffers, the
// specialized pipeline, tiled dispatch (two tiles in flight) and readback into
// an Image.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <span>
#include <stdexcept>

#include "buffer_plan.h"
#include "context.h"
#include "gpu_scene.h"
#include "aov_files.h"
#include "image.h"

namespace rt::vk {

// A window of the full image, in pixels; x1 and y1 exclusive.
struct Region {
    uint32_t x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    uint32_t width() const { return x1 - x0; }
    uint32_t height() const { return y1 - y0; }
};

struct RenderOptions {
    Region region;                 // empty (x1 == 0) = the whole image
    uint32_t maxTilePixels = 0;    // 0 = kDefaultTilePixels; the device's limits may lower it
    std::function<void(double)> onProgress;  // fraction done, called after each tile
    const std::atomic<bool>* cancel = nullptr;  // checked between tiles
    uint32_t samples = 1;          // N: each pixel the mean of N x N camera rays
    // A listed pass: renders only these pixels (y * width + x of the full
    // image, inside region) into *listTarget, an image of the region.
    std::span<const uint32_t> pixelList;
    Image* listTarget = nullptr;
};

struct RenderStats {
    uint64_t primaryRays = 0, shadowRays = 0, reflectionRays = 0, refractionRays = 0;  // when counting was specialized in
    uint64_t supersampledPixels = 0;  // pixels given N x N camera rays
    double pipelineSeconds = 0;  // shader module + pipeline creation
    double uploadSeconds = 0;    // scene buffers
    double gpuSeconds = 0;       // sum of dispatch times from timestamp queries (or wall clock)
    bool gpuTimeFromTimestamps = false;
    double renderSeconds = 0;    // wall clock of the tile loop, readback included
    double readbackSeconds = 0;  // copying tiles into the image
    uint32_t tiles = 0;
    uint32_t tileRows = 0;           // from the buffer plan
    uint64_t sceneBufferBytes = 0;   // from the buffer plan
    uint64_t tileBufferBytes = 0;    // all per-tile buffers of all tiles in flight
    uint64_t totalRays() const { return primaryRays + shadowRays + reflectionRays + refractionRays; }
};

class RenderCancelled : public std::runtime_error {
public:
    RenderCancelled() : std::runtime_error("render cancelled") {}
};

// The SPIR-V variant for a precision on this device; throws if unavailable.
std::span<const uint32_t> renderKernelSpirv(const Context& ctx, Precision precision);

// What the plan is checked against, from the device's properties.
DeviceLimits deviceLimits(const Context& ctx);
uint64_t largestHostVisibleHeap(const VkPhysicalDeviceMemoryProperties& memory);

// The buffer plan render() executes for these options; check its problem
// before rendering to refuse a scene or image the device cannot hold.
BufferPlan planRender(const Context& ctx, const GpuScene& scene, const RenderOptions& options);

// Renders options.region (default: the whole image). When the scene was packed
// with writeAovs, `aovs` (if given) receives the region's AOVs as well.
// Throws std::runtime_error with the plan's problem when the device cannot
// hold its buffers (callers that refuse earlier check planRender first).
Image render(const Context& ctx, const GpuScene& scene, const RenderOptions& options, RenderStats& stats,
             AovImages* aovs = nullptr);

}  // namespace rt::vk
