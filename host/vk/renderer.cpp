#include "renderer.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <iterator>
#include <numeric>
#include <stdexcept>

#include "buffer.h"
#include "check.h"
#include "embedded_shaders.h"
#include "kernel.h"

namespace rt::vk {
namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
}

// How often a wait for a tile reports progress: a display's clock keeps
// moving through a long tile; counting finished invocations, often enough
// that a bar moves by a percent at a time.
constexpr double kWaitReportSeconds = 0.1;
constexpr double kCountedWaitReportSeconds = 0.002;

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

// Everything render() creates, destroyed in one place on every exit path.
struct Resources {
    const Context& ctx;
    std::vector<Buffer> buffers;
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
        for (Buffer& b : buffers) destroyBuffer(ctx, b);
    }
};

Region wholeImageOr(const Region& region, const GpuScene& scene) {
    return region.x1 == 0 ? Region{0, 0, scene.width, scene.height} : region;
}

VkDescriptorType descriptorType(BufferKind kind) {
    switch (kind) {
        case BufferKind::Uniform: return VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
        case BufferKind::Texel: return VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER;
        case BufferKind::Storage: break;
    }
    return VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
}

// A scene buffer on its binding; texel buffers through a view of their texel format.
void bindPlanned(const Context& ctx, Kernel& kernel, uint32_t set, const PlannedBuffer& planned, const Buffer& buffer) {
    if (planned.kind != BufferKind::Texel) return bindBuffer(ctx, kernel, set, planned.binding, buffer);
    VkFormat format = planned.texelBytes == 4 ? VK_FORMAT_R32_UINT : VK_FORMAT_R32G32B32A32_SFLOAT;
    bindTexelBuffer(ctx, kernel, set, planned.binding, buffer, format);
}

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

// What one pass renders: every pixel of the region, or a list of them; with
// N x N camera rays each, one per invocation.
struct Pass {
    uint32_t samples = 1;
    std::span<const uint32_t> pixelList;  // y * width + x of the full image; empty: the region
    bool countProgress = false;           // the kernel counts finished invocations
    bool listed() const { return !pixelList.empty(); }
};

// Invocations a dispatch of `tile` runs (every lane of every workgroup counts
// itself, inside the tile or not).
uint64_t invocationsOf(const gpu::TileParams& tile, const Pass& pass) {
    const uint32_t group = RT_WORKGROUP_X * RT_WORKGROUP_Y;
    if (pass.listed()) return uint64_t(groupCount(tile.size.x * pass.samples * pass.samples, group)) * group;
    return uint64_t(groupCount(tile.size.x * pass.samples, RT_WORKGROUP_X)) *
           groupCount(tile.size.y * pass.samples, RT_WORKGROUP_Y) * group;
}

// The scene's constants with the pass's own: samples per axis, a listed pass.
// AOVs come from centre rays only: a listed or supersampled pass writes none.
Specialization passSpecialization(const GpuScene& scene, const Pass& pass) {
    Specialization specialization = scene.specialization;
    specialization[RT_SPEC_SAMPLES] = pass.samples;
    specialization[RT_SPEC_LISTED] = pass.listed() ? 1u : 0u;
    specialization[RT_SPEC_COUNT_PROGRESS] = pass.countProgress ? 1u : 0u;
    if (pass.listed() || pass.samples > 1) specialization[RT_SPEC_WRITE_AOVS] = 0u;
    return specialization;
}

VkBufferUsageFlags usageOf(BufferKind kind) {
    switch (kind) {
        case BufferKind::Uniform: return VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT;
        case BufferKind::Texel: return VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT;
        case BufferKind::Storage: break;
    }
    return VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
}

// The plan's scene buffers, in plan order, holding the packed arrays (zeros
// past their data: an empty array still gets one element).
void uploadSceneBuffers(const Context& ctx, const BufferPlan& plan, Resources& res) {
    for (const PlannedBuffer& planned : plan.buffers) {
        if (planned.perTile) continue;
        res.buffers.push_back(createBuffer(ctx, planned.bytes, usageOf(planned.kind), BufferUse::Upload));
        Buffer& b = res.buffers.back();
        std::memset(b.mapped, 0, planned.bytes);
        if (!planned.contents.empty()) std::memcpy(b.mapped, planned.contents.data(), planned.contents.size());
        flushForDevice(ctx, b, 0, planned.bytes);
    }
}

// The render kernel specialized to the scene and pass, with one descriptor set per tile in flight.
Kernel buildPipeline(const Context& ctx, const GpuScene& scene, const BufferPlan& plan,
                     const Specialization& specialization) {
    KernelDesc desc;
    desc.spirv = renderKernelSpirv(ctx, scene.precision);
    desc.bindings.assign(RT_BINDING_COUNT, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER);
    for (const PlannedBuffer& planned : plan.buffers) desc.bindings[planned.binding] = descriptorType(planned.kind);
    desc.pushConstantSize = sizeof(gpu::TileParams);
    desc.specialization = specialization;
    desc.setCount = kTilesInFlight;
    return createKernel(ctx, desc);
}

// Per tile in flight: the scene buffers and its own per-tile buffers bound to
// its descriptor set, a command buffer and a fence; timestamp queries for all.
void createTileSlots(const Context& ctx, const BufferPlan& plan, Resources& res) {
    VkCommandPoolCreateInfo poolInfo{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    poolInfo.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    poolInfo.queueFamilyIndex = ctx.queueFamily;
    RT_VK_CHECK(vkCreateCommandPool(ctx.device, &poolInfo, nullptr, &res.pool));
    if (ctx.timestampValidBits > 0) {
        VkQueryPoolCreateInfo q{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
        q.queryType = VK_QUERY_TYPE_TIMESTAMP;
        q.queryCount = 2 * kTilesInFlight;
        RT_VK_CHECK(vkCreateQueryPool(ctx.device, &q, nullptr, &res.queries));
    }
    for (Slot& s : res.slots) {
        uint32_t set = uint32_t(&s - res.slots);
        size_t sceneIndex = 0;
        for (const PlannedBuffer& planned : plan.buffers)
            if (!planned.perTile) bindPlanned(ctx, res.kernel, set, planned, res.buffers[sceneIndex++]);
        s.buffers.reserve(plan.buffers.size());  // the pointers below stay valid
        for (const PlannedBuffer& planned : plan.buffers) {
            if (!planned.perTile) continue;
            s.buffers.push_back(
                createBuffer(ctx, planned.bytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, BufferUse::Readback));
            bindBuffer(ctx, res.kernel, set, planned.binding, s.buffers.back());
            if (planned.binding == RT_BINDING_OUTPUT) s.output = &s.buffers.back();
            if (planned.binding == RT_BINDING_COUNTERS) s.counters = &s.buffers.back();
            if (planned.binding == RT_BINDING_AOVS) s.aovs = &s.buffers.back();
            if (planned.binding == RT_BINDING_PIXEL_LIST) s.pixelList = &s.buffers.back();
        }
        VkCommandBufferAllocateInfo alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
        alloc.commandPool = res.pool;
        alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
        alloc.commandBufferCount = 1;
        RT_VK_CHECK(vkAllocateCommandBuffers(ctx.device, &alloc, &s.cmd));
        VkFenceCreateInfo fenceInfo{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
        RT_VK_CHECK(vkCreateFence(ctx.device, &fenceInfo, nullptr, &s.fence));
    }
}

// Where finished tiles go: the region's colour image and, when the scene
// writes them and the caller asked, its AOV images; a listed pass writes its
// pixels into the caller's image of the region instead.
struct Readback {
    Region region;
    uint32_t imageWidth = 0;  // of the full image, for listed pixel indices
    Pass pass;
    Image image;
    Image* listTarget = nullptr;
    AovImages* aovs = nullptr;
    Image& target() { return listTarget ? *listTarget : image; }
};

Readback allocateReadback(const Region& region, uint32_t imageWidth, const Pass& pass, Image* listTarget,
                          bool writeAovs, AovImages* aovs) {
    Readback out;
    out.region = region;
    out.imageWidth = imageWidth;
    out.pass = pass;
    if (pass.listed()) {
        if (!listTarget) throw std::invalid_argument("a listed pass needs a target image");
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

// One pass over the region: bands of tileRows whole rows, top first; over a
// list: runs of the plan's row width, origin.x where each run starts.
std::vector<gpu::TileParams> tilesOf(const Region& region, const BufferPlan& plan, const Pass& pass) {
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

// Records and submits one dispatch of `tile` on a free slot, with its ray
// counters zeroed and timestamps around it.
void dispatchTile(const Context& ctx, Resources& res, uint32_t slotIndex, const gpu::TileParams& tile,
                  const Pass& pass) {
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
    RT_VK_CHECK(vkQueueSubmit(ctx.queue, 1, &submit, s.fence));
    s.pending = true;
}

// Waits for the slot's tile, calling whileWaiting (if set) every
// kWaitReportSeconds, so that a progress display keeps its clock running
// through a long tile.
void waitForTile(const Context& ctx, Slot& s, const std::function<void()>& whileWaiting, bool counted) {
    const uint64_t timeout =
        whileWaiting ? uint64_t((counted ? kCountedWaitReportSeconds : kWaitReportSeconds) * 1e9) : UINT64_MAX;
    VkResult result;
    while ((result = vkWaitForFences(ctx.device, 1, &s.fence, VK_TRUE, timeout)) == VK_TIMEOUT) whileWaiting();
    check(result, "vkWaitForFences(ctx.device, 1, &s.fence, VK_TRUE, timeout)");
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
                           " needed more loop iterations than the device runs in one invocation "
                           "(llvmpipe stops them after " + std::to_string(kLlvmpipeLoopIterations) +
                           "), so the image would be wrong; " + res.loopLimitAdvice);
    stats.readbackSeconds += secondsSince(copyStart);
    if (res.queries) {
        uint64_t ticks[2];
        RT_VK_CHECK(vkGetQueryPoolResults(ctx.device, res.queries, 2 * slotIndex, 2, sizeof(ticks), ticks,
                                          sizeof(uint64_t), VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
        stats.gpuSeconds += double(ticks[1] - ticks[0]) * ctx.properties.limits.timestampPeriod * 1e-9;
    }
}

// Every tile dispatched in order with kTilesInFlight in flight: a slot's
// previous tile is collected just before the slot is reused, so one tile
// renders while the other is read back. Progress is the fraction of the
// region's rows (a list's pixels) collected; a stop request is honoured
// before each dispatch.
void renderTiles(const Context& ctx, Resources& res, const std::vector<gpu::TileParams>& tiles,
                 const RenderOptions& options, Readback& out, RenderStats& stats) {
    const bool listed = out.pass.listed();
    const double totalWork = listed ? double(out.pass.pixelList.size()) : double(out.region.height());
    uint64_t workDone = 0;
    // The work of the tiles still in flight, by the share of their invocations
    // that have finished (read while the device writes it: only a display's hint).
    auto inFlight = [&] {
        double work = 0;
        for (const Slot& s : res.slots) {
            if (!s.pending || !out.pass.countProgress) continue;
            invalidateForHost(ctx, *s.counters);
            const auto* counters = static_cast<const volatile gpu::RayCounters*>(s.counters->mapped);
            double share = std::min(1.0, double(counters->finished) / double(invocationsOf(s.tile, out.pass)));
            work += share * (listed ? s.tile.size.x : s.tile.size.y);
        }
        return work;
    };
    std::function<void()> report;
    if (options.onProgress) report = [&] { options.onProgress((double(workDone) + inFlight()) / totalWork); };
    auto collect = [&](uint32_t slotIndex) {
        Slot& s = res.slots[slotIndex];
        if (!s.pending) return;
        waitForTile(ctx, s, report, out.pass.countProgress);
        collectTile(ctx, res, slotIndex, out, stats);
        workDone += listed ? s.tile.size.x : s.tile.size.y;
        if (report) report();
    };
    for (size_t t = 0; t < tiles.size(); ++t) {
        if (options.cancel && options.cancel->load()) throw RenderCancelled();
        const uint32_t slotIndex = uint32_t(t % kTilesInFlight);
        collect(slotIndex);
        dispatchTile(ctx, res, slotIndex, tiles[t], out.pass);
        ++stats.tiles;
    }
    for (size_t t = tiles.size(); t < tiles.size() + kTilesInFlight; ++t) collect(uint32_t(t % kTilesInFlight));
}

}  // namespace

std::span<const uint32_t> renderKernelSpirv(const Context& ctx, Precision precision) {
    if (precision == Precision::Float64) {
        if (!ctx.float64Enabled)
            throw FailureError("precision float64 needs shaderFloat64, which " + ctx.info.name + " lacks");
        return spirv::raytrace_f64();
    }
    return spirv::raytrace_f32();
}

DeviceLimits deviceLimits(const Context& ctx) {
    VkPhysicalDeviceMaintenance3Properties maintenance3{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_MAINTENANCE_3_PROPERTIES};
    VkPhysicalDeviceProperties2 props{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
    props.pNext = &maintenance3;
    vkGetPhysicalDeviceProperties2(ctx.physicalDevice, &props);
    DeviceLimits limits;
    limits.maxStorageBufferRange = ctx.properties.limits.maxStorageBufferRange;
    limits.maxUniformBufferRange = ctx.properties.limits.maxUniformBufferRange;
    limits.maxTexelBufferElements = ctx.properties.limits.maxTexelBufferElements;
    limits.maxMemoryAllocationSize = maintenance3.maxMemoryAllocationSize;
    limits.hostVisibleHeapBytes = largestHostVisibleHeap(ctx.memoryProperties);
    if (ctx.info.name.find("llvmpipe") != std::string::npos)  // lavapipe names its device after llvmpipe
        limits.maxLoopIterations = kLlvmpipeLoopIterations;
    return limits;
}

uint64_t largestHostVisibleHeap(const VkPhysicalDeviceMemoryProperties& memory) {
    uint64_t largest = 0;
    for (uint32_t t = 0; t < memory.memoryTypeCount; ++t)
        if (memory.memoryTypes[t].propertyFlags & VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT)
            largest = std::max<uint64_t>(largest, memory.memoryHeaps[memory.memoryTypes[t].heapIndex].size);
    return largest;
}

BufferPlan planRender(const Context& ctx, const GpuScene& scene, const RenderOptions& options) {
    Region region = wholeImageOr(options.region, scene);
    PassShape pass{options.samples * options.samples, !options.pixelList.empty()};
    if (pass.listed)
        return planBuffers(scene, uint32_t(options.pixelList.size()), 1, options.maxTilePixels, deviceLimits(ctx),
                           pass);
    return planBuffers(scene, region.width(), region.height(), options.maxTilePixels, deviceLimits(ctx), pass);
}

Image render(const Context& ctx, const GpuScene& scene, const RenderOptions& options, RenderStats& stats,
             AovImages* aovs) {
    const Region region = wholeImageOr(options.region, scene);
    if (region.x0 >= region.x1 || region.y0 >= region.y1 || region.x1 > scene.width || region.y1 > scene.height)
        throw std::invalid_argument("render region outside the image");
    const BufferPlan plan = planRender(ctx, scene, options);
    if (plan.problem) throw FailureError(*plan.problem);
    stats.tileRows = plan.tileRows;
    stats.sceneBufferBytes = plan.sceneBytes;
    stats.tileBufferBytes = plan.tileBytes;

    Resources res(ctx);
    res.loopLimitAdvice = loopLimitAdvice(scene, kLlvmpipeLoopIterations);
    auto start = Clock::now();
    uploadSceneBuffers(ctx, plan, res);
    stats.uploadSeconds = secondsSince(start);
    start = Clock::now();
    const Pass pass{options.samples, options.pixelList, options.countProgress && bool(options.onProgress)};
    const Specialization specialization = passSpecialization(scene, pass);
    res.kernel = buildPipeline(ctx, scene, plan, specialization);
    stats.pipelineSeconds = secondsSince(start);
    createTileSlots(ctx, plan, res);
    Readback out = allocateReadback(region, scene.width, pass, options.listTarget,
                                    specialization[RT_SPEC_WRITE_AOVS] != 0, aovs);

    start = Clock::now();
    renderTiles(ctx, res, tilesOf(region, plan, pass), options, out, stats);
    stats.renderSeconds = secondsSince(start);
    stats.gpuTimeFromTimestamps = res.queries != VK_NULL_HANDLE;
    if (!stats.gpuTimeFromTimestamps) stats.gpuSeconds = stats.renderSeconds;
    return std::move(out.image);
}

}  // namespace rt::vk
