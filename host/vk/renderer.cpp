#include "renderer.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <iterator>
#include <numeric>

#include "buffer.h"
#include "check.h"
#include "driver_facts.h"
#include "embedded_shaders.h"
#include "kernel.h"
#include "stopwatch.h"
#include "tile_loop.h"

namespace rt::vk {
namespace {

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

VkBufferUsageFlags usageOf(BufferKind kind) {
    switch (kind) {
        case BufferKind::Uniform: return VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT;
        case BufferKind::Texel: return VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT;
        case BufferKind::Storage: break;
    }
    return VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
}

// The render kernel specialized to the scene and pass, with one descriptor set per tile in flight.
Kernel buildPipeline(const Context& ctx, const GpuScene& scene, const BufferPlan& plan,
                     const Specialization& specialization, const SpecializedKernel* specialized) {
    KernelDesc desc;
    desc.spirv = renderKernelSpirv(ctx, scene.precision);
    if (specialized) desc.spirv = specialized->moduleFor(desc.spirv, specialization);
    desc.bindings.assign(RT_BINDING_COUNT, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER);
    for (const PlannedBuffer& planned : plan.buffers) desc.bindings[planned.binding] = descriptorType(planned.kind);
    desc.pushConstantSize = sizeof(gpu::TileParams);
    desc.specialization = specialization;
    desc.setCount = kTilesInFlight;
    return createKernel(ctx, desc);
}

// Per tile in flight: the scene buffers and its own per-tile buffers bound to
// its descriptor set, a command buffer and a fence; timestamp queries for all.
void createTileSlots(const Context& ctx, const BufferPlan& plan, const UploadedScene& scene, Resources& res) {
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
            if (!planned.perTile) bindPlanned(ctx, res.kernel, set, planned, scene.buffers()[sceneIndex++]);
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

}  // namespace

// AOVs come from centre rays only: a listed or supersampled pass writes none.
Specialization passSpecialization(const GpuScene& scene, const Pass& pass) {
    Specialization specialization = scene.specialization;
    specialization[RT_SPEC_SAMPLES] = pass.samples;
    specialization[RT_SPEC_LISTED] = pass.listed() ? 1u : 0u;
    specialization[RT_SPEC_COUNT_PROGRESS] = pass.countProgress ? 1u : 0u;
    if (pass.listed() || pass.samples > 1) specialization[RT_SPEC_WRITE_AOVS] = 0u;
    return specialization;
}

std::span<const uint32_t> renderKernelModule(Precision precision) {
    return precision == Precision::Float64 ? spirv::raytrace_f64() : spirv::raytrace_f32();
}

std::span<const uint32_t> renderKernelSpirv(const Context& ctx, Precision precision) {
    if (precision == Precision::Float64 && !ctx.float64Enabled)
        throw FailureError("precision float64 needs shaderFloat64, which " + ctx.info.name + " lacks");
    return renderKernelModule(precision);
}

BufferPlan planRender(const Context& ctx, const GpuScene& scene, const RenderOptions& options,
                      std::optional<uint32_t> listedPixels) {
    const PixelRect region = windowOrWholeImage(options.region, scene.width, scene.height);
    const uint32_t listed = listedPixels.value_or(uint32_t(options.pixelList.size()));
    PassShape pass{options.samples * options.samples, listed > 0};
    DeviceLimits limits = deviceLimits(ctx);
    // Only a flat loop past the limit the probe tests for needs the device measured.
    if (flatLoopIterations(scene) > kLlvmpipeLoopIterations) limits.maxLoopIterations = loopIterationLimit(ctx);
    if (pass.listed) return planBuffers(scene, listed, 1, options.maxTilePixels, limits, pass);
    return planBuffers(scene, region.width(), region.height(), options.maxTilePixels, limits, pass);
}

// The scene buffers in plan order, holding the packed arrays (zeros past their
// data: an empty array still gets one element).
UploadedScene::UploadedScene(const Context& ctx, const GpuScene& scene) : ctx_(ctx), scene_(scene) {
    const auto start = Clock::now();
    const std::vector<PlannedBuffer> planned = planSceneBuffers(scene);
    buffers_.reserve(planned.size());
    try {
        for (const PlannedBuffer& p : planned) {
            buffers_.push_back(createBuffer(ctx, p.bytes, usageOf(p.kind), BufferUse::Upload));
            Buffer& b = buffers_.back();
            std::memset(b.mapped, 0, p.bytes);
            if (!p.contents.empty()) std::memcpy(b.mapped, p.contents.data(), p.contents.size());
            flushForDevice(ctx, b, 0, p.bytes);
        }
    } catch (...) {
        for (Buffer& b : buffers_) destroyBuffer(ctx, b);
        throw;
    }
    uploadSeconds_ = secondsSince(start);
}

UploadedScene::~UploadedScene() {
    for (Buffer& b : buffers_) destroyBuffer(ctx_, b);
}

void refuseProblem(const Context& ctx, const BufferPlan& plan) {
    if (plan.problem) throw InputError(*plan.problem);
    checkFileSizeLimit(ctx, plan);
}

Image render(const Context& ctx, const GpuScene& scene, const RenderOptions& options, RenderStats& stats,
             AovImages* aovs) {
    const BufferPlan plan = planRender(ctx, scene, options);
    refuseProblem(ctx, plan);
    const UploadedScene uploaded(ctx, scene);
    stats.uploadSeconds = uploaded.uploadSeconds();
    return renderPass(ctx, uploaded, plan, options, stats, aovs);
}

Image renderPass(const Context& ctx, const UploadedScene& uploaded, const BufferPlan& plan,
                 const RenderOptions& options, RenderStats& stats, AovImages* aovs) {
    const GpuScene& scene = uploaded.scene();
    const PixelRect region = windowOrWholeImage(options.region, scene.width, scene.height);
    if (region.x0 >= region.x1 || region.y0 >= region.y1 || region.x1 > scene.width || region.y1 > scene.height)
        throw BugError("render region outside the image");
    stats.tileRows = plan.tileRows;
    stats.sceneBufferBytes = plan.sceneBytes;
    stats.tileBufferBytes = plan.tileBytes;

    Resources res(ctx);
    res.loopLimitAdvice = loopLimitAdvice(scene, kLlvmpipeLoopIterations);
    auto start = Clock::now();
    const Pass pass{options.samples, options.pixelList, options.countProgress && bool(options.onProgress)};
    const Specialization specialization = passSpecialization(scene, pass);
    res.kernel = buildPipeline(ctx, scene, plan, specialization, options.specialized);
    stats.pipelineSeconds = secondsSince(start);
    createTileSlots(ctx, plan, uploaded, res);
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
