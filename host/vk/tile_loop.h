// The tile loop of one render pass: the tiles of a region (or of a pixel
// list), each dispatched on a slot of the pass's resources, waited for and
// read back into the pass's images, kTilesInFlight at a time. Internal to
// host/vk: renderer.cpp creates the resources and calls renderTiles.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "aov_files.h"
#include "buffer.h"
#include "buffer_plan.h"
#include "context.h"
#include "image.h"
#include "kernel.h"
#include "pixel_rect.h"
#include "renderer.h"

namespace rt::vk {

// A tile in flight: its own output, counter and AOV buffers, in plan order.
struct Slot {
    std::vector<Buffer> buffers;
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    VkFence fence = VK_NULL_HANDLE;
    bool pending = false;
    gpu::TileParams tile{};
    const Buffer* output = nullptr;
    const Buffer* counters = nullptr;
    const Buffer* aovs = nullptr;
    const Buffer* pixelList = nullptr;
};

// Everything one pass creates, destroyed in one place on every exit path.
struct Resources {
    const Context& ctx;
    Kernel kernel;
    VkCommandPool pool = VK_NULL_HANDLE;
    VkQueryPool queries = VK_NULL_HANDLE;
    Slot slots[kTilesInFlight];
    std::string loopLimitAdvice;  // for a render the device's loop limit cut short

    explicit Resources(const Context& c) : ctx(c) {}
    ~Resources() {
        // Tiles still in flight (an exception mid-loop) must finish before their buffers go.
        for (Slot& s : slots)
            if (s.pending) vkWaitForFences(ctx.device, 1, &s.fence, VK_TRUE, UINT64_MAX);
        for (Slot& s : slots) {
            if (s.fence) vkDestroyFence(ctx.device, s.fence, nullptr);
            for (Buffer& b : s.buffers) destroyBuffer(ctx, b);
        }
        if (queries) vkDestroyQueryPool(ctx.device, queries, nullptr);
        if (pool) vkDestroyCommandPool(ctx.device, pool, nullptr);
        destroyKernel(ctx, kernel);
    }
};

// What one pass renders: every pixel of the region, or a list of them; with
// N x N camera rays each, one per invocation.
struct Pass {
    uint32_t samples = 1;
    std::span<const uint32_t> pixelList;  // y * width + x of the full image; empty: the region
    bool countProgress = false;           // the kernel counts finished invocations
    bool listed() const { return !pixelList.empty(); }
};

// The scene's constants with the pass's own: samples per axis, a listed pass,
// the progress count; AOVs come from centre rays only.
Specialization passSpecialization(const GpuScene& scene, const Pass& pass);

// Where finished tiles go: the region's colour image and, when the scene
// writes them and the caller asked, its AOV images; a listed pass writes its
// pixels into the caller's image of the region instead.
struct Readback {
    PixelRect region;
    uint32_t imageWidth = 0;  // of the full image, for listed pixel indices
    Pass pass;
    Image image;
    Image* listTarget = nullptr;
    AovImages* aovs = nullptr;
    Image& target() { return listTarget ? *listTarget : image; }
};

Readback allocateReadback(const PixelRect& region, uint32_t imageWidth, const Pass& pass, Image* listTarget,
                          bool writeAovs, AovImages* aovs);

// One pass over the region: bands of tileRows whole rows, top first; over a
// list: runs of the plan's row width, origin.x where each run starts.
std::vector<gpu::TileParams> tilesOf(const PixelRect& region, const BufferPlan& plan, const Pass& pass);

// Every tile dispatched in order with kTilesInFlight in flight: a slot's
// previous tile is collected just before the slot is reused, so one tile
// renders while the other is read back. Progress is the fraction of the
// region's rows (a list's pixels) collected, after each tile and, while the
// kernel counts, from a watcher thread; a stop request is honoured before
// each dispatch.
void renderTiles(const Context& ctx, Resources& res, const std::vector<gpu::TileParams>& tiles,
                 const RenderOptions& options, Readback& out, RenderStats& stats);

}  // namespace rt::vk
