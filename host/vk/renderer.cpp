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

constexpr uint32_t kSlots = 2;  // tiles in flight: one rendering while one is read back

// A scene array, read by the kernel as a uniform texel buffer.
template <typename T>
Buffer uploadArray(const Context& ctx, const std::vector<T>& items) {
    // Vulkan has no zero-sized buffers; an empty array still gets one element.
    VkDeviceSize size = std::max<VkDeviceSize>(sizeof(T), items.size() * sizeof(T));
    Buffer b = createBuffer(ctx, size, VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT, BufferUse::Upload);
    std::memset(b.mapped, 0, size);
    if (!items.empty()) std::memcpy(b.mapped, items.data(), items.size() * sizeof(T));
    return b;
}

struct Slot {
    Buffer output;
    Buffer counters;
    Buffer aovs;
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    VkFence fence = VK_NULL_HANDLE;
    bool pending = false;
    gpu::TileParams tile{};
};

// Everything render() creates, destroyed in one place on every exit path.
struct Resources {
    const Context& ctx;
    std::vector<Buffer> buffers;
    Kernel kernel;
    VkCommandPool pool = VK_NULL_HANDLE;
    VkQueryPool queries = VK_NULL_HANDLE;
    Slot slots[kSlots];

    explicit Resources(const Context& c) : ctx(c) {}
    ~Resources() {
        // Tiles still in flight (an exception mid-loop) must finish before their buffers go.
        for (Slot& s : slots)
            if (s.pending) vkWaitForFences(ctx.device, 1, &s.fence, VK_TRUE, UINT64_MAX);
        for (Slot& s : slots) {
            if (s.fence) vkDestroyFence(ctx.device, s.fence, nullptr);
            destroyBuffer(ctx, s.output);
            destroyBuffer(ctx, s.counters);
            destroyBuffer(ctx, s.aovs);
        }
        if (queries) vkDestroyQueryPool(ctx.device, queries, nullptr);
        if (pool) vkDestroyCommandPool(ctx.device, pool, nullptr);
        destroyKernel(ctx, kernel);
        for (Buffer& b : buffers) destroyBuffer(ctx, b);
    }
};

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

Image render(const Context& ctx, const GpuScene& scene, const RenderOptions& options, RenderStats& stats,
             AovImages* aovs) {
    Region region = options.region;
    if (region.x1 == 0) region = {0, 0, scene.width, scene.height};
    if (region.x0 >= region.x1 || region.y0 >= region.y1 || region.x1 > scene.width || region.y1 > scene.height)
        throw std::invalid_argument("render region outside the image");

    Resources res(ctx);
    auto start = Clock::now();
    gpu::FrameParams frame = scene.frame;
    Buffer frameBuffer = createBuffer(ctx, sizeof(frame), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, BufferUse::Upload);
    res.buffers.push_back(frameBuffer);
    std::memcpy(frameBuffer.mapped, &frame, sizeof(frame));
    res.buffers.push_back(uploadArray(ctx, scene.spheres));
    res.buffers.push_back(uploadArray(ctx, scene.triangles));
    res.buffers.push_back(uploadArray(ctx, scene.cylinders));
    res.buffers.push_back(uploadArray(ctx, scene.materials));
    res.buffers.push_back(uploadArray(ctx, scene.lights));
    res.buffers.push_back(uploadArray(ctx, scene.bvh4Nodes));
    res.buffers.push_back(uploadArray(ctx, scene.bvhPrimitives));
    res.buffers.push_back(uploadArray(ctx, scene.normals));
    stats.uploadSeconds = secondsSince(start);
    // res.buffers[i + 1] (after the frame) belongs to the i-th of these texel-buffer bindings.
    struct TexelBinding {
        uint32_t binding;
        VkFormat format;
    };
    const TexelBinding sceneBindings[] = {
        {RT_BINDING_SPHERES, VK_FORMAT_R32G32B32A32_SFLOAT},   {RT_BINDING_TRIANGLES, VK_FORMAT_R32G32B32A32_SFLOAT},
        {RT_BINDING_CYLINDERS, VK_FORMAT_R32G32B32A32_SFLOAT}, {RT_BINDING_MATERIALS, VK_FORMAT_R32G32B32A32_SFLOAT},
        {RT_BINDING_LIGHTS, VK_FORMAT_R32G32B32A32_SFLOAT},    {RT_BINDING_BVH_NODES, VK_FORMAT_R32G32B32A32_SFLOAT},
        {RT_BINDING_BVH_PRIMS, VK_FORMAT_R32_UINT},           {RT_BINDING_NORMALS, VK_FORMAT_R32G32B32A32_SFLOAT}};

    start = Clock::now();
    KernelDesc desc;
    desc.spirv = renderKernelSpirv(ctx, scene.precision);
    desc.bindings.assign(RT_BINDING_COUNT, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER);
    desc.bindings[RT_BINDING_FRAME] = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
    for (const TexelBinding& t : sceneBindings) desc.bindings[t.binding] = VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER;
    desc.pushConstantSize = sizeof(gpu::TileParams);
    desc.specialization = scene.specialization;
    desc.setCount = kSlots;
    res.kernel = createKernel(ctx, desc);
    stats.pipelineSeconds = secondsSince(start);

    // Tiles are bands of whole region rows, as many as fit the pixel budget.
    uint32_t maxPixels = options.maxTilePixels ? options.maxTilePixels : kDefaultTilePixels;
    maxPixels = uint32_t(std::min<uint64_t>(maxPixels, ctx.properties.limits.maxStorageBufferRange / sizeof(float[4])));
    uint32_t tileRows = std::clamp<uint32_t>(maxPixels / region.width(), 1, region.height());
    uint32_t tileCount = (region.height() + tileRows - 1) / tileRows;
    VkDeviceSize outputSize = VkDeviceSize(tileRows) * region.width() * sizeof(float[4]);
    const bool writeAovs = scene.specialization[RT_SPEC_WRITE_AOVS] != 0;
    // Without AOVs the binding still needs a buffer; one vec4 does.
    VkDeviceSize aovSize = writeAovs ? outputSize * RT_AOV_VEC4S : sizeof(float[4]);

    VkCommandPoolCreateInfo poolInfo{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    poolInfo.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    poolInfo.queueFamilyIndex = ctx.queueFamily;
    RT_VK_CHECK(vkCreateCommandPool(ctx.device, &poolInfo, nullptr, &res.pool));
    const bool timestamps = ctx.timestampValidBits > 0;
    if (timestamps) {
        VkQueryPoolCreateInfo q{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
        q.queryType = VK_QUERY_TYPE_TIMESTAMP;
        q.queryCount = 2 * kSlots;
        RT_VK_CHECK(vkCreateQueryPool(ctx.device, &q, nullptr, &res.queries));
    }
    for (Slot& s : res.slots) {
        s.output = createBuffer(ctx, outputSize, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, BufferUse::Readback);
        s.counters = createBuffer(ctx, sizeof(gpu::RayCounters), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                                  BufferUse::Readback);
        s.aovs = createBuffer(ctx, aovSize, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, BufferUse::Readback);
        VkCommandBufferAllocateInfo alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
        alloc.commandPool = res.pool;
        alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
        alloc.commandBufferCount = 1;
        RT_VK_CHECK(vkAllocateCommandBuffers(ctx.device, &alloc, &s.cmd));
        uint32_t set = uint32_t(&s - res.slots);
        bindBuffer(ctx, res.kernel, set, RT_BINDING_FRAME, res.buffers[0]);
        for (uint32_t b = 0; b < std::size(sceneBindings); ++b)
            bindTexelBuffer(ctx, res.kernel, set, sceneBindings[b].binding, res.buffers[b + 1], sceneBindings[b].format);
        bindBuffer(ctx, res.kernel, set, RT_BINDING_OUTPUT, s.output);
        bindBuffer(ctx, res.kernel, set, RT_BINDING_COUNTERS, s.counters);
        bindBuffer(ctx, res.kernel, set, RT_BINDING_AOVS, s.aovs);
        VkFenceCreateInfo fenceInfo{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
        RT_VK_CHECK(vkCreateFence(ctx.device, &fenceInfo, nullptr, &s.fence));
    }

    Image image;
    image.width = region.width();
    image.height = region.height();
    image.rgba.resize(size_t(image.width) * image.height * 4);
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
        invalidateForHost(ctx, s.output);
        const float* src = static_cast<const float*>(s.output.mapped);
        for (uint32_t row = 0; row < s.tile.size.y; ++row) {
            uint32_t y = s.tile.origin.y - region.y0 + row;
            std::memcpy(image.pixel(0, y), src + size_t(row) * s.tile.size.x * 4,
                        size_t(s.tile.size.x) * sizeof(float[4]));
        }
        if (aovs && writeAovs) {
            invalidateForHost(ctx, s.aovs);
            const float* aovSrc = static_cast<const float*>(s.aovs.mapped);
            for (uint32_t row = 0; row < s.tile.size.y; ++row) {
                uint32_t y = s.tile.origin.y - region.y0 + row;
                for (uint32_t x = 0; x < s.tile.size.x; ++x) {
                    const float* texel = aovSrc + (size_t(row) * s.tile.size.x + x) * RT_AOV_VEC4S * 4;
                    std::memcpy(aovs->normalDepth.pixel(x, y), texel + RT_AOV_NORMAL_DEPTH * 4, sizeof(float[4]));
                    std::memcpy(aovs->albedo.pixel(x, y), texel + RT_AOV_ALBEDO * 4, sizeof(float[4]));
                }
            }
        }
        invalidateForHost(ctx, s.counters);
        const auto* counters = static_cast<const gpu::RayCounters*>(s.counters.mapped);
        stats.primaryRays += counters->primary;
        stats.shadowRays += counters->shadow;
        stats.reflectionRays += counters->reflection;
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
        uint32_t slotIndex = t % kSlots;
        Slot& s = res.slots[slotIndex];
        if (s.pending) {
            collect(slotIndex);
            if (options.onProgress) options.onProgress(double(t + 1 - kSlots) / tileCount);
        }
        uint32_t rowStart = region.y0 + t * tileRows;
        s.tile.origin = {region.x0, rowStart};
        s.tile.size = {region.width(), std::min(tileRows, region.y1 - rowStart)};
        s.tile.rowStride = spreadingStride(groupCount(s.tile.size.y, RT_WORKGROUP_Y));
        std::memset(s.counters.mapped, 0, sizeof(gpu::RayCounters));

        RT_VK_CHECK(vkResetFences(ctx.device, 1, &s.fence));
        RT_VK_CHECK(vkResetCommandBuffer(s.cmd, 0));
        VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
        begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
        RT_VK_CHECK(vkBeginCommandBuffer(s.cmd, &begin));
        if (timestamps) {
            vkCmdResetQueryPool(s.cmd, res.queries, 2 * slotIndex, 2);
            vkCmdWriteTimestamp(s.cmd, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, res.queries, 2 * slotIndex);
        }
        recordDispatch(s.cmd, res.kernel, slotIndex, groupCount(s.tile.size.x, RT_WORKGROUP_X),
                       groupCount(s.tile.size.y, RT_WORKGROUP_Y), &s.tile, sizeof(s.tile));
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
    for (uint32_t t = tileCount; t < tileCount + kSlots; ++t) {
        uint32_t slotIndex = t % kSlots;
        if (res.slots[slotIndex].pending) collect(slotIndex);
    }
    if (options.onProgress) options.onProgress(1.0);
    stats.renderSeconds = secondsSince(start);
    stats.gpuTimeFromTimestamps = timestamps;
    if (!timestamps) stats.gpuSeconds = stats.renderSeconds;
    return image;
}

}  // namespace rt::vk
