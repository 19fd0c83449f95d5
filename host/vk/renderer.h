// Renders a packed scene on a Vulkan context, one step per function in
// renderer.cpp: upload the buffer plan's scene buffers, build the specialized
// pipeline, create the tiles in flight, then the tile loop (dispatch one tile,
// wait, read it back) over bands of rows.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <span>

#include "buffer_plan.h"
#include "aov_files.h"
#include "context.h"
#include "error.h"
#include "gpu_scene.h"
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
    // Fraction done: after each tile and, with countProgress, every few
    // milliseconds from the tiles' own count of finished invocations, on a
    // watcher thread (so a bar moves in fine steps through few tiles, while
    // lavapipe holds the render thread inside vkQueueSubmit for a whole tile).
    // May be called from either thread.
    std::function<void(double)> onProgress;
    bool countProgress = false;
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

// options.cancel was set: the render stopped between tiles.
class RenderCancelled : public Error {
public:
    RenderCancelled() : Error(ErrorKind::Cancelled, "render cancelled") {}
};

// The SPIR-V variant for a precision on this device; FailureError if unavailable.
std::span<const uint32_t> renderKernelSpirv(const Context& ctx, Precision precision);

// What the plan is checked against, from the device's properties.
DeviceLimits deviceLimits(const Context& ctx);
uint64_t largestHostVisibleHeap(const VkPhysicalDeviceMemoryProperties& memory);

// The buffer plan render() executes for these options; check its problem
// before rendering to refuse a scene or image the device cannot hold.
BufferPlan planRender(const Context& ctx, const GpuScene& scene, const RenderOptions& options);

// Renders options.region (default: the whole image). When the scene was packed
// with writeAovs, `aovs` (if given) receives the region's AOVs as well.
// Throws FailureError with the plan's problem when the device cannot hold its
// buffers (callers that refuse before rendering check planRender first).
Image render(const Context& ctx, const GpuScene& scene, const RenderOptions& options, RenderStats& stats,
             AovImages* aovs = nullptr);

}  // namespace rt::vk
