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

// A stride near rows / golden ratio and coprime with rows, so y -> y * stride
// % rows permutes the rows and sends consecutive ones far apart.
uint32_t spreadingStride(uint32_t rows) {
    uint32_t stride = std::max<uint32_t>(1, uint32_t(rows * 0.6180339887));
    while (std::gcd(stride, rows) != 1) ++stride;
    return stride;
}

}  // namespace

std::span<const uint32_t> renderKernelSpirv(const Context& ctx, Precision precision) {
    if (precision == Precision::Float64) {
        if (!ctx.float64Enabled)
            throw std::runtime_error("precision float64 needs shaderFloat64, which " + ctx.info.name + " lacks");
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
    if (pass.listed) return planBuffers(scene, uint32_t(options.pixelList.size()), 1, options.maxTilePixels, deviceLimits(ctx), pass);
    return planBuffers(scene, region.width(), region.height(), options.maxTilePixels, deviceLimits(ctx), pass);
}

Image render(const Context& ctx, const GpuScene& scene, const RenderOptions& options, RenderStats& stats,
             AovImages* aovs) {
    const Region region = wholeImageOr(options.region, scene);
    if (region.x0 >= region.x1 || region.y0 >= region.y1 || region.x1 > scene.width || region.y1 > scene.height)
        throw std::invalid_argument("render region outside the image");
    const BufferPlan plan = planRender(ctx, scene, options);
    if (plan.problem) throw std::runtime_error(*plan.problem);
    stats.tileRows = plan.tileRows;
    stats.sceneBufferBytes = plan.sceneBytes;
    stats.tileBufferBytes = plan.tileBytes;

    Resources res(ctx);
    auto start = Clock::now();
    std::vector<const PlannedBuffer*> perTile;
    for (const PlannedBuffer& planned : plan.buffers) {
        if (planned.perTile) {
            perTile.push_back(&planned);
            continue;
        }
        VkBufferUsageFlags usage = planned.kind == BufferKind::Uniform ? VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT
                                   : planned.kind == BufferKind::Texel ? VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT
                                                                       : VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
        res.buffers.push_back(createBuffer(ctx, planned.bytes, usage, BufferUse::Upload));
        Buffer& b = res.buffers.back();
        std::memset(b.mapped, 0, planned.bytes);
        if (!planned.contents.empty()) std::memcpy(b.mapped, planned.contents.data(), planned.contents.size());
        flushForDevice(ctx, b, 0, planned.bytes);
    }
    stats.uploadSeconds = secondsSince(start);

    start = Clock::now();
    KernelDesc desc;
    desc.spirv = renderKernelSpirv(ctx, scene.precision);
    desc.bindings.assign(RT_BINDING_COUNT, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER);
    for (const PlannedBuffer& planned : plan.buffers)
        desc.bindings[planned.binding] = descriptorType(planned.kind);
    desc.pushConstantSize = sizeof(gpu::TileParams);
    // The pass's own constants: samples per axis, and a listed pass writes no AOVs.
    const bool listed = !options.pixelList.empty();
    Specialization specialization = scene.specialization;
    specialization[RT_SPEC_SAMPLES] = options.samples;
    specialization[RT_SPEC_LISTED] = listed ? 1u : 0u;
    if (listed) specialization[RT_SPEC_WRITE_AOVS] = 0u;
    desc.specialization = specialization;
    desc.setCount = kTilesInFlight;
    res.kernel = createKernel(ctx, desc);
    stats.pipelineSeconds = secondsSince(start);

    const uint32_t tileRows = plan.tileRows, tileCount = plan.tileCount;
    const bool writeAovs = specialization[RT_SPEC_WRITE_AOVS] != 0;
    const uint32_t samplesPerPixel = options.samples * options.samples;

    VkCommandPoolCreateInfo poolInfo{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    poolInfo.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    poolInfo.queueFamilyIndex = ctx.queueFamily;
    RT_VK_CHECK(vkCreateCommandPool(ctx.device, &poolInfo, nullptr, &res.pool));
    const bool timestamps = ctx.timestampValidBits > 0;
    if (timestamps) {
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
        s.buffers.reserve(perTile.size());  // the pointers below stay valid
        for (const PlannedBuffer* planned : perTile) {
            s.buffers.push_back(
                createBuffer(ctx, planned->bytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, BufferUse::Readback));
            bindBuffer(ctx, res.kernel, set, planned->binding, s.buffers.back());
            if (planned->binding == RT_BINDING_OUTPUT) s.output = &s.buffers.back();
            if (planned->binding == RT_BINDING_COUNTERS) s.counters = &s.buffers.back();
            if (planned->binding == RT_BINDING_AOVS) s.aovs = &s.buffers.back();
            if (planned->binding == RT_BINDING_PIXEL_LIST) s.pixelList = &s.buffers.back();
        }
        VkCommandBufferAllocateInfo alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
        alloc.commandPool = res.pool;
        alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
        alloc.commandBufferCount = 1;
        RT_VK_CHECK(vkAllocateCommandBuffers(ctx.device, &alloc, &s.cmd));
        VkFenceCreateInfo fenceInfo{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
        RT_VK_CHECK(vkCreateFence(ctx.device, &fenceInfo, nullptr, &s.fence));
    }

    Image image;
    if (!listed) {
        image.width = region.width();
        image.height = region.height();
        image.rgba.resize(size_t(image.width) * image.height * 4);
    } else if (!options.listTarget) {
        throw std::invalid_argument("a listed pass needs a target image");
    }
    if (aovs && writeAovs) {
        for (Image* aov : {&aovs->normalDepth, &aovs->albedo}) {
            aov->width = image.width;
            aov->height = image.height;
            aov->rgba.assign(image.rgba.size(), 0.0f);
        }
    }

    auto collect = [&](uint32_t slotIndex) {
        Slot& s = res.slots[slotIndex];
        RT_VK_CHECK(vkWaitForFences(ctx.device, 1, &s.fence, VK_TRUE, UINT64_MAX));
        s.pending = false;
        auto copyStart = Clock::now();
        invalidateForHost(ctx, *s.output);
        const float* src = static_cast<const float*>(s.output->mapped);
        if (listed) {
            for (uint32_t k = 0; k < s.tile.size.x; ++k) {
                uint32_t index = options.pixelList[s.tile.origin.x + k];
                averageSamples(src + size_t(k) * samplesPerPixel * 4, size_t(options.samples) * 4, options.samples,
                               options.listTarget->pixel(index % scene.width - region.x0, index / scene.width - region.y0));
            }
        } else if (options.samples > 1) {
            const size_t sampleRow = size_t(s.tile.size.x) * options.samples * 4;  // floats per row of samples
            for (uint32_t row = 0; row < s.tile.size.y; ++row) {
                uint32_t y = s.tile.origin.y - region.y0 + row;
                for (uint32_t x = 0; x < s.tile.size.x; ++x)
                    averageSamples(src + row * options.samples * sampleRow + size_t(x) * options.samples * 4,
                                   sampleRow, options.samples, image.pixel(x, y));
            }
        }
        for (uint32_t row = 0; !listed && options.samples == 1 && row < s.tile.size.y; ++row) {
            uint32_t y = s.tile.origin.y - region.y0 + row;
            std::memcpy(image.pixel(0, y), src + size_t(row) * s.tile.size.x * 4,
                        size_t(s.tile.size.x) * sizeof(float[4]));
        }
        if (aovs && writeAovs) {
            invalidateForHost(ctx, *s.aovs);
            const float* aovSrc = static_cast<const float*>(s.aovs->mapped);
            for (uint32_t row = 0; row < s.tile.size.y; ++row) {
                uint32_t y = s.tile.origin.y - region.y0 + row;
                for (uint32_t x = 0; x < s.tile.size.x; ++x) {
                    const float* texel = aovSrc + (size_t(row) * s.tile.size.x + x) * RT_AOV_VEC4S * 4;
                    std::memcpy(aovs->normalDepth.pixel(x, y), texel + RT_AOV_NORMAL_DEPTH * 4, sizeof(float[4]));
                    std::memcpy(aovs->albedo.pixel(x, y), texel + RT_AOV_ALBEDO * 4, sizeof(float[4]));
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
            throw std::runtime_error(
                std::to_string(counters->truncated) +
                " camera rays needed more loop iterations than the device runs in one invocation (llvmpipe stops "
                "them after 65535), so the image would be wrong; lower max_depth or set render.min_weight");
        stats.readbackSeconds += secondsSince(copyStart);
        if (timestamps) {
            uint64_t ticks[2];
            RT_VK_CHECK(vkGetQueryPoolResults(ctx.device, res.queries, 2 * slotIndex, 2, sizeof(ticks), ticks,
                                              sizeof(uint64_t), VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
            stats.gpuSeconds += double(ticks[1] - ticks[0]) * ctx.properties.limits.timestampPeriod * 1e-9;
        }
    };

    start = Clock::now();
    for (uint32_t t = 0; t < tileCount; ++t) {
        if (options.cancel && options.cancel->load()) throw RenderCancelled();
        uint32_t slotIndex = t % kTilesInFlight;
        Slot& s = res.slots[slotIndex];
        if (s.pending) {
            collect(slotIndex);
            if (options.onProgress) options.onProgress(double(t + 1 - kTilesInFlight) / tileCount);
        }
        if (listed) {
            // Tile t: the t-th run of the list; origin.x is where it starts.
            uint32_t first = t * plan.regionWidth;
            s.tile.origin = {first, 0};
            s.tile.size = {std::min<uint32_t>(plan.regionWidth, uint32_t(options.pixelList.size()) - first), 1};
            s.tile.rowStride = 1;
            std::memcpy(s.pixelList->mapped, options.pixelList.data() + first, size_t(s.tile.size.x) * sizeof(uint32_t));
            flushForDevice(ctx, *s.pixelList, 0, size_t(s.tile.size.x) * sizeof(uint32_t));
        } else {
            uint32_t rowStart = region.y0 + t * tileRows;
            s.tile.origin = {region.x0, rowStart};
            s.tile.size = {region.width(), std::min(tileRows, region.y1 - rowStart)};
            s.tile.rowStride = spreadingStride(groupCount(s.tile.size.y * options.samples, RT_WORKGROUP_Y));
        }
        std::memset(s.counters->mapped, 0, sizeof(gpu::RayCounters));
        flushForDevice(ctx, *s.counters, 0, sizeof(gpu::RayCounters));

        RT_VK_CHECK(vkResetFences(ctx.device, 1, &s.fence));
        RT_VK_CHECK(vkResetCommandBuffer(s.cmd, 0));
        VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
        begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
        RT_VK_CHECK(vkBeginCommandBuffer(s.cmd, &begin));
        if (timestamps) {
            vkCmdResetQueryPool(s.cmd, res.queries, 2 * slotIndex, 2);
            vkCmdWriteTimestamp(s.cmd, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, res.queries, 2 * slotIndex);
        }
        // One invocation per camera ray: N x N per pixel.
        if (listed)
            recordDispatch(s.cmd, res.kernel, slotIndex,
                           groupCount(s.tile.size.x * samplesPerPixel, RT_WORKGROUP_X * RT_WORKGROUP_Y), 1, &s.tile,
                           sizeof(s.tile));
        else
            recordDispatch(s.cmd, res.kernel, slotIndex, groupCount(s.tile.size.x * options.samples, RT_WORKGROUP_X),
                           groupCount(s.tile.size.y * options.samples, RT_WORKGROUP_Y), &s.tile, sizeof(s.tile));
        if (timestamps)
            vkCmdWriteTimestamp(s.cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, res.queries, 2 * slotIndex + 1);
        RT_VK_CHECK(vkEndCommandBuffer(s.cmd));
        VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
        submit.commandBufferCount = 1;
        submit.pCommandBuffers = &s.cmd;
        RT_VK_CHECK(vkQueueSubmit(ctx.queue, 1, &submit, s.fence));
        s.pending = true;
        ++stats.tiles;
    }
    for (uint32_t t = tileCount; t < tileCount + kTilesInFlight; ++t) {
        uint32_t slotIndex = t % kTilesInFlight;
        if (res.slots[slotIndex].pending) collect(slotIndex);
    }
    if (options.onProgress) options.onProgress(1.0);
    stats.renderSeconds = secondsSince(start);
    stats.gpuTimeFromTimestamps = timestamps;
    if (!timestamps) stats.gpuSeconds = stats.renderSeconds;
    return image;
}

}  // namespace rt::vk
