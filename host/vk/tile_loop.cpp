#include "tile_loop.h"

#include <algorithm>
#include <cstring>
#include <numeric>
#include <thread>

#include "check.h"
#include "driver_facts.h"
#include "stopwatch.h"
#include "work_tally.h"

namespace rt::vk {
namespace {

// How often a watcher reads the kernel's count of finished invocations: often
// enough that a bar moves by at most a percent at a time.
constexpr double kWorkWatchSeconds = 0.002;

// A stride near rows / golden ratio and coprime with rows, so y -> y * stride
// % rows permutes the rows and sends consecutive ones far apart.
uint32_t spreadingStride(uint32_t rows) {
    uint32_t stride = std::max<uint32_t>(1, uint32_t(rows * 0.6180339887));
    while (std::gcd(stride, rows) != 1) ++stride;
    return stride;
}

// The mean of the N x N sample colours of one pixel, rows b outer and columns a
// inner, summed in float: samples[b * rowFloats + a * 4 + c]. RGB averaged,
// alpha 1.
void averageSamples(const float* samples, size_t rowFloats, uint32_t n, float* pixel) {
    float sum[3] = {0.0f, 0.0f, 0.0f};
    for (uint32_t b = 0; b < n; ++b)
        for (uint32_t a = 0; a < n; ++a)
            for (int c = 0; c < 3; ++c) sum[c] += samples[b * rowFloats + a * 4 + c];
    const float count = float(n * n);
    for (int c = 0; c < 3; ++c) pixel[c] = sum[c] / count;
    pixel[3] = 1.0f;
}

// Invocations a dispatch of `tile` runs (every lane of every workgroup counts
// itself, inside the tile or not).
uint64_t invocationsOf(const gpu::TileParams& tile, const Pass& pass) {
    const uint32_t group = RT_WORKGROUP_X * RT_WORKGROUP_Y;
    if (pass.listed()) return uint64_t(groupCount(tile.size.x * pass.samples * pass.samples, group)) * group;
    return uint64_t(groupCount(tile.size.x * pass.samples, RT_WORKGROUP_X)) *
           groupCount(tile.size.y * pass.samples, RT_WORKGROUP_Y) * group;
}

// Records and submits one dispatch of `tile` on a free slot, with its ray
// counters zeroed and timestamps around it.
void dispatchTile(const Context& ctx, Resources& res, uint32_t slotIndex, const gpu::TileParams& tile,
                  const Pass& pass, WorkTally& tally) {
    Slot& s = res.slots[slotIndex];
    s.tile = tile;
    if (pass.listed()) {
        const size_t bytes = size_t(tile.size.x) * sizeof(uint32_t);
        std::memcpy(s.pixelList->mapped, pass.pixelList.data() + tile.origin.x, bytes);
        flushForDevice(ctx, *s.pixelList, 0, bytes);
    }
    std::memset(s.counters->mapped, 0, sizeof(gpu::RayCounters));
    flushForDevice(ctx, *s.counters, 0, sizeof(gpu::RayCounters));

    RT_VK_CHECK(vkResetFences(ctx.device, 1, &s.fence));
    RT_VK_CHECK(vkResetCommandBuffer(s.cmd, 0));
    VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    RT_VK_CHECK(vkBeginCommandBuffer(s.cmd, &begin));
    if (res.queries) {
        vkCmdResetQueryPool(s.cmd, res.queries, 2 * slotIndex, 2);
        vkCmdWriteTimestamp(s.cmd, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, res.queries, 2 * slotIndex);
    }
    // One invocation per camera ray: N x N per pixel.
    if (pass.listed())
        recordDispatch(s.cmd, res.kernel, slotIndex,
                       groupCount(tile.size.x * pass.samples * pass.samples, RT_WORKGROUP_X * RT_WORKGROUP_Y), 1,
                       &s.tile, sizeof(s.tile));
    else
        recordDispatch(s.cmd, res.kernel, slotIndex, groupCount(tile.size.x * pass.samples, RT_WORKGROUP_X),
                       groupCount(tile.size.y * pass.samples, RT_WORKGROUP_Y), &s.tile, sizeof(s.tile));
    if (res.queries) vkCmdWriteTimestamp(s.cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, res.queries, 2 * slotIndex + 1);
    RT_VK_CHECK(vkEndCommandBuffer(s.cmd));
    VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    submit.commandBufferCount = 1;
    submit.pCommandBuffers = &s.cmd;
    tally.started(slotIndex, pass.countProgress ? s.counters : nullptr, invocationsOf(tile, pass),
                  pass.listed() ? tile.size.x : tile.size.y);
    RT_VK_CHECK(vkQueueSubmit(ctx.queue, 1, &submit, s.fence));
    s.pending = true;
}

void waitForTile(const Context& ctx, Slot& s) {
    RT_VK_CHECK(vkWaitForFences(ctx.device, 1, &s.fence, VK_TRUE, UINT64_MAX));
    s.pending = false;
}

// A finished tile's rows into the image (and AOVs), its ray counters and GPU time into the stats.
void collectTile(const Context& ctx, const Resources& res, uint32_t slotIndex, Readback& out, RenderStats& stats) {
    const Slot& s = res.slots[slotIndex];
    auto copyStart = Clock::now();
    invalidateForHost(ctx, *s.output);
    const float* src = static_cast<const float*>(s.output->mapped);
    const uint32_t n = out.pass.samples;
    if (out.pass.listed()) {
        // Listed pixel k's samples are k·N² … k·N² + N² − 1, a fastest.
        for (uint32_t k = 0; k < s.tile.size.x; ++k) {
            uint32_t index = out.pass.pixelList[s.tile.origin.x + k];
            averageSamples(src + size_t(k) * n * n * 4, size_t(n) * 4, n,
                           out.target().pixel(index % out.imageWidth - out.region.x0,
                                              index / out.imageWidth - out.region.y0));
        }
    } else if (n > 1) {
        const size_t sampleRow = size_t(s.tile.size.x) * n * 4;  // floats per row of samples
        for (uint32_t row = 0; row < s.tile.size.y; ++row) {
            uint32_t y = s.tile.origin.y - out.region.y0 + row;
            for (uint32_t x = 0; x < s.tile.size.x; ++x)
                averageSamples(src + row * n * sampleRow + size_t(x) * n * 4, sampleRow, n, out.image.pixel(x, y));
        }
    } else {
        for (uint32_t row = 0; row < s.tile.size.y; ++row) {
            uint32_t y = s.tile.origin.y - out.region.y0 + row;
            std::memcpy(out.image.pixel(0, y), src + size_t(row) * s.tile.size.x * 4,
                        size_t(s.tile.size.x) * sizeof(float[4]));
        }
    }
    if (out.aovs) {
        invalidateForHost(ctx, *s.aovs);
        const float* aovSrc = static_cast<const float*>(s.aovs->mapped);
        for (uint32_t row = 0; row < s.tile.size.y; ++row) {
            uint32_t y = s.tile.origin.y - out.region.y0 + row;
            for (uint32_t x = 0; x < s.tile.size.x; ++x) {
                const float* texel = aovSrc + (size_t(row) * s.tile.size.x + x) * RT_AOV_VEC4S * 4;
                std::memcpy(out.aovs->normalDepth.pixel(x, y), texel + RT_AOV_NORMAL_DEPTH * 4, sizeof(float[4]));
                std::memcpy(out.aovs->albedo.pixel(x, y), texel + RT_AOV_ALBEDO * 4, sizeof(float[4]));
            }
        }
    }
    invalidateForHost(ctx, *s.counters);
    const auto* counters = static_cast<const gpu::RayCounters*>(s.counters->mapped);
    auto count = [](uint32_t low, uint32_t high) { return uint64_t(high) << 32 | low; };
    stats.primaryRays += count(counters->primary, counters->primaryHigh);
    stats.shadowRays += count(counters->shadow, counters->shadowHigh);
    stats.reflectionRays += count(counters->reflection, counters->reflectionHigh);
    stats.refractionRays += count(counters->refraction, counters->refractionHigh);
    if (counters->truncated != 0)
        throw FailureError(std::to_string(counters->truncated) + (counters->truncated == 1 ? " camera ray" : " camera rays") +
                           " needed more loop iterations than the device runs in one invocation (" + ctx.info.name +
                           " stops them after " + std::to_string(loopIterationLimit(ctx)) +
                           "), so the image would be wrong; " + res.loopLimitAdvice);
    stats.readbackSeconds += secondsSince(copyStart);
    if (res.queries) {
        uint64_t ticks[2];
        RT_VK_CHECK(vkGetQueryPoolResults(ctx.device, res.queries, 2 * slotIndex, 2, sizeof(ticks), ticks,
                                          sizeof(uint64_t), VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
        stats.gpuSeconds += double(ticks[1] - ticks[0]) * ctx.properties.limits.timestampPeriod * 1e-9;
    }
}

// The collected tiles' rows (a listed pass's pixels), all from the top of the
// region (the list's start), and the images they went into.
void keepFinished(std::span<const gpu::TileParams> collected, Readback& out, FinishedPart& finished) {
    finished.rows = finished.listedPixels = 0;
    if (out.pass.listed()) {
        for (const gpu::TileParams& tile : collected) finished.listedPixels += tile.size.x;
        return;
    }
    for (const gpu::TileParams& tile : collected) finished.rows += tile.size.y;
    finished.image = std::move(out.image);
    if (out.aovs) finished.aovs = *out.aovs;
}

}  // namespace

Readback allocateReadback(const PixelRect& region, uint32_t imageWidth, const Pass& pass, Image* listTarget,
                          bool writeAovs, AovImages* aovs) {
    Readback out;
    out.region = region;
    out.imageWidth = imageWidth;
    out.pass = pass;
    if (pass.listed()) {
        if (!listTarget) throw BugError("a listed pass needs a target image");
        out.listTarget = listTarget;
        return out;
    }
    out.image.width = region.width();
    out.image.height = region.height();
    out.image.rgba.resize(size_t(out.image.width) * out.image.height * 4);
    if (aovs && writeAovs) {
        out.aovs = aovs;
        for (Image* aov : {&aovs->normalDepth, &aovs->albedo}) {
            aov->width = out.image.width;
            aov->height = out.image.height;
            aov->rgba.assign(out.image.rgba.size(), 0.0f);
        }
    }
    return out;
}

std::vector<gpu::TileParams> tilesOf(const PixelRect& region, const BufferPlan& plan, const Pass& pass) {
    std::vector<gpu::TileParams> tiles;
    if (pass.listed()) {
        const uint32_t count = uint32_t(pass.pixelList.size());
        for (uint32_t first = 0; first < count; first += plan.regionWidth) {
            gpu::TileParams tile{};
            tile.origin = {first, 0};
            tile.size = {std::min(plan.regionWidth, count - first), 1};
            tile.rowStride = 1;
            tiles.push_back(tile);
        }
        return tiles;
    }
    for (uint32_t rowStart = region.y0; rowStart < region.y1; rowStart += plan.tileRows) {
        gpu::TileParams tile{};
        tile.origin = {region.x0, rowStart};
        tile.size = {region.width(), std::min(plan.tileRows, region.y1 - rowStart)};
        tile.rowStride = spreadingStride(groupCount(tile.size.y * pass.samples, RT_WORKGROUP_Y));
        tiles.push_back(tile);
    }
    return tiles;
}

void renderTiles(const Context& ctx, Resources& res, const std::vector<gpu::TileParams>& tiles,
                 const RenderOptions& options, Readback& out, RenderStats& stats) {
    WorkTally tally(ctx, out.pass.listed() ? double(out.pass.pixelList.size()) : double(out.region.height()));
    std::jthread watcher;
    if (options.onProgress) {
        options.onProgress(tally.fraction());  // the tiles begin: where a display starts measuring the rate
        if (out.pass.countProgress) watcher = watchWork(tally, kWorkWatchSeconds, options.onProgress);
    }
    auto collect = [&](uint32_t slotIndex) {
        Slot& s = res.slots[slotIndex];
        if (!s.pending) return;
        waitForTile(ctx, s);
        collectTile(ctx, res, slotIndex, out, stats);
        tally.collected(slotIndex);
        if (options.onProgress) options.onProgress(tally.fraction());
    };
    // The tiles in flight when tile `next` would be dispatched, collected in order.
    auto collectInFlight = [&](size_t next) {
        for (size_t t = next; t < next + kTilesInFlight; ++t) collect(uint32_t(t % kTilesInFlight));
    };
    for (size_t t = 0; t < tiles.size(); ++t) {
        if (options.cancel && options.cancel->load()) {
            if (options.finished) {
                collectInFlight(t);
                keepFinished(std::span(tiles).first(t), out, *options.finished);
            }
            throw RenderCancelled();
        }
        const uint32_t slotIndex = uint32_t(t % kTilesInFlight);
        collect(slotIndex);
        dispatchTile(ctx, res, slotIndex, tiles[t], out.pass, tally);
        ++stats.tiles;
    }
    collectInFlight(tiles.size());
}


}  // namespace rt::vk
