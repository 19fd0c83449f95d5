#include "buffer_plan.h"

#include <algorithm>
#include <cstdio>

namespace rt {
namespace {

// "150.00 MiB (157286400 bytes)": readable, and exact for anyone comparing limits.
std::string bytesText(uint64_t bytes) {
    char text[64];
    std::snprintf(text, sizeof text, "%.2f MiB (%llu bytes)", double(bytes) / double(1ull << 20),
                  static_cast<unsigned long long>(bytes));
    return text;
}

template <class T>
PlannedBuffer sceneArray(const char* name, uint32_t binding, const std::vector<T>& items) {
    PlannedBuffer b;
    b.name = name;
    b.binding = binding;
    b.kind = BufferKind::Texel;
    static_assert(sizeof(T) % 16 == 0 || sizeof(T) == 4, "scene arrays are RGBA32F or R32_UINT texels");
    b.texelBytes = sizeof(T) % 16 == 0 ? 16 : 4;
    b.elementBytes = sizeof(T);
    b.elements = items.size();
    // Vulkan has no zero-sized buffers; an empty array still gets one (zeroed) element.
    b.bytes = std::max<uint64_t>(1, items.size()) * sizeof(T);
    b.contents = std::as_bytes(std::span(items));
    return b;
}

PlannedBuffer perTileBuffer(const char* name, uint32_t binding, uint64_t bytes) {
    PlannedBuffer b;
    b.name = name;
    b.binding = binding;
    b.elementBytes = bytes;
    b.elements = 1;
    b.bytes = bytes;
    b.perTile = true;
    return b;
}

// The binding's limit as the message names it.
struct Limit {
    uint64_t bytes;
    std::string name;
};

Limit bindingLimit(const PlannedBuffer& b, const DeviceLimits& limits) {
    // A texel buffer's range is counted in texels (saturating: kUnlimitedDevice is all ones).
    uint64_t texelRange = b.texelBytes && limits.maxTexelBufferElements > UINT64_MAX / b.texelBytes
                              ? UINT64_MAX
                              : limits.maxTexelBufferElements * b.texelBytes;
    Limit range = b.kind == BufferKind::Uniform ? Limit{limits.maxUniformBufferRange, "maxUniformBufferRange"}
                  : b.kind == BufferKind::Texel
                      ? Limit{texelRange, "maxTexelBufferElements (" + std::to_string(limits.maxTexelBufferElements) +
                                              " texels of " + std::to_string(b.texelBytes) + " B)"}
                      : Limit{limits.maxStorageBufferRange, "maxStorageBufferRange"};
    if (limits.maxMemoryAllocationSize < range.bytes) return {limits.maxMemoryAllocationSize, "maxMemoryAllocationSize"};
    return range;
}

uint64_t saturatingMultiply(uint64_t a, uint64_t b) { return b != 0 && a > UINT64_MAX / b ? UINT64_MAX : a * b; }
uint64_t saturatingAdd(uint64_t a, uint64_t b) { return a > UINT64_MAX - b ? UINT64_MAX : a + b; }

uint64_t primitiveCount(const GpuScene& scene) {
    return scene.spheres.size() + scene.triangles.size() + scene.cylinders.size();
}

// Nodes of one camera ray's tree at max_depth `depth`: the mirror chain's
// depth + 1, or the whole binary tree, 2^(depth + 1) - 1, when a material transmits.
uint64_t rayTreeNodes(const GpuScene& scene, uint64_t depth) {
    if (scene.specialization[RT_SPEC_TRANSPARENT] == 0) return saturatingAdd(depth, 1);
    return depth >= 63 ? UINT64_MAX : (uint64_t(2) << depth) - 1;
}

// The flat path per node: every primitive for the nearest hit and again per
// light for its shadow feeler, plus the light loop and the loop's exit.
uint64_t flatIterationsPerNode(uint64_t primitives, uint64_t lights) {
    return saturatingAdd(saturatingMultiply(primitives, saturatingAdd(1, lights)), saturatingAdd(lights, 1));
}

// A BVH walk per node takes at least one iteration for the nearest hit and one
// per shadow feeler, plus the light loop.
uint64_t bvhIterationsPerNodeAtLeast(uint64_t lights) {
    return saturatingAdd(saturatingMultiply(2, lights), 1);
}

std::optional<std::string> sceneArrayProblem(const PlannedBuffer& b, const DeviceLimits& limits) {
    Limit limit = bindingLimit(b, limits);
    if (b.bytes <= limit.bytes) return std::nullopt;
    return std::string("scene array ") + b.name + " (" + std::to_string(b.elements) + " x " +
           std::to_string(b.elementBytes) + " B) needs " + bytesText(b.bytes) + " but the device's " + limit.name + " is " +
           bytesText(limit.bytes) + ", room for " + std::to_string(limit.bytes / b.elementBytes) + " " + b.name +
           "; render a smaller scene";
}

}  // namespace

std::vector<PlannedBuffer> planSceneBuffers(const GpuScene& scene) {
    PlannedBuffer frame;
    frame.name = "frame parameters";
    frame.binding = RT_BINDING_FRAME;
    frame.kind = BufferKind::Uniform;
    frame.elementBytes = frame.bytes = sizeof(scene.frame);
    frame.elements = 1;
    frame.contents = std::as_bytes(std::span(&scene.frame, 1));
    return {frame,
            sceneArray("spheres", RT_BINDING_SPHERES, scene.spheres),
            sceneArray("triangles", RT_BINDING_TRIANGLES, scene.triangles),
            sceneArray("cylinders", RT_BINDING_CYLINDERS, scene.cylinders),
            sceneArray("materials", RT_BINDING_MATERIALS, scene.materials),
            sceneArray("lights", RT_BINDING_LIGHTS, scene.lights),
            sceneArray("BVH nodes", RT_BINDING_BVH_NODES, scene.bvh4Quantized),
            sceneArray("BVH leaf entries", RT_BINDING_BVH_PRIMS, scene.bvhLeaves),
            sceneArray("vertex normals", RT_BINDING_NORMALS, scene.normals)};
}

uint64_t flatLoopIterations(const GpuScene& scene) {
    if (scene.specialization[RT_SPEC_USE_BVH] != 0) return 0;
    return saturatingMultiply(rayTreeNodes(scene, scene.specialization[RT_SPEC_MAX_DEPTH]),
                              flatIterationsPerNode(primitiveCount(scene), scene.lights.size()));
}

std::string loopIterationsText(uint64_t iterations) {
    return iterations == UINT64_MAX ? "more than 2^64" : std::to_string(iterations);
}

std::string loopLimitAdvice(const GpuScene& scene, uint64_t limit) {
    const bool bvh = scene.specialization[RT_SPEC_USE_BVH] != 0;
    const uint64_t depth = scene.specialization[RT_SPEC_MAX_DEPTH];
    const uint64_t primitives = primitiveCount(scene);
    const uint64_t lights = scene.lights.size();
    // Per node of the ray tree: the flat path's exact count, or the least any BVH walk takes.
    auto perNode = [&](bool withBvh, uint64_t lightCount) {
        return withBvh ? bvhIterationsPerNodeAtLeast(lightCount) : flatIterationsPerNode(primitives, lightCount);
    };
    auto fits = [&](bool withBvh, uint64_t atDepth, uint64_t lightCount) {
        return saturatingMultiply(rayTreeNodes(scene, atDepth), perNode(withBvh, lightCount)) <= limit;
    };
    std::vector<std::string> options;
    if (!bvh && fits(true, depth, lights)) options.push_back("use the BVH (--accel bvh or auto)");
    if (depth > 0 && fits(bvh, 0, lights)) {
        uint64_t best = 0;  // the deepest tree that fits; fits() only grows false with depth
        while (best + 1 < depth && fits(bvh, best + 1, lights)) ++best;
        options.push_back("lower max_depth to " + std::to_string(best) + " (--max-depth)");
    }
    if (lights > 0 && fits(bvh, depth, 0)) {
        uint64_t low = 0, high = lights - 1;  // the most lights that fit, by bisection
        while (low < high) {
            const uint64_t mid = low + (high - low + 1) / 2;
            if (fits(bvh, depth, mid)) {
                low = mid;
            } else {
                high = mid - 1;
            }
        }
        options.push_back("use at most " + std::to_string(low) + " lights");
    }
    if (scene.specialization[RT_SPEC_TRANSPARENT] != 0) options.push_back("set render.min_weight > 0");
    if (options.empty()) return "render a scene with fewer primitives";
    std::string advice = options.front();
    for (std::size_t i = 1; i < options.size(); ++i) advice += (i + 1 == options.size() ? " or " : ", ") + options[i];
    return advice;
}

namespace {

// A per-tile binding whose size grows with the tile's rows.
struct RowScaled {
    const char* name;
    uint32_t binding;
    uint64_t rowBytes;
};

// The per-tile bindings of a pass over rows of `width` pixels: the output
// (one colour per camera ray; the host averages a pixel's samples), the AOVs
// and the pixel list where the pass has them.
std::vector<RowScaled> rowScaledBuffers(uint32_t width, PassShape pass, bool writeAovs) {
    const uint64_t pixelBytes = sizeof(float[4]);
    std::vector<RowScaled> rowScaled = {
        {"tile output", RT_BINDING_OUTPUT, uint64_t(width) * pixelBytes * std::max(1u, pass.raysPerPixel)}};
    if (writeAovs) rowScaled.push_back({"tile AOVs", RT_BINDING_AOVS, uint64_t(width) * pixelBytes * RT_AOV_VEC4S});
    if (pass.listed) rowScaled.push_back({"pixel list", RT_BINDING_PIXEL_LIST, uint64_t(width) * sizeof(uint32_t)});
    return rowScaled;
}

// Rows per tile: as many as the pixel budget allows and every per-tile
// binding can hold (at least one); a binding that cannot hold one row is the
// plan's problem.
uint32_t tileRowsThatFit(const std::vector<RowScaled>& rowScaled, uint32_t width, uint32_t height,
                         uint32_t tilePixels, const DeviceLimits& limits, BufferPlan& plan) {
    uint64_t rows = std::clamp<uint64_t>(tilePixels / std::max(1u, width), 1, std::max(1u, height));
    for (const RowScaled& r : rowScaled) {
        Limit limit = bindingLimit(perTileBuffer(r.name, r.binding, r.rowBytes), limits);
        uint64_t fit = limit.bytes / std::max<uint64_t>(1, r.rowBytes);
        if (fit == 0 && !plan.problem)
            plan.problem = std::string("one row of ") + std::to_string(width) + " pixels needs " +
                           bytesText(r.rowBytes) + " of " + r.name + " but the device's " + limit.name + " is " +
                           bytesText(limit.bytes) + "; render a narrower image or region";
        rows = std::max<uint64_t>(1, std::min(rows, fit));
    }
    return uint32_t(rows);
}

std::optional<std::string> loopLimitProblem(const GpuScene& scene, const DeviceLimits& limits) {
    const uint64_t iterations = flatLoopIterations(scene);
    if (iterations <= limits.maxLoopIterations) return std::nullopt;
    return "the loop over every primitive (" + std::to_string(primitiveCount(scene)) +
           " of them, --accel none) needs up to " + loopIterationsText(iterations) +
           " loop iterations per camera ray, but this device stops the loops of an invocation after " +
           std::to_string(limits.maxLoopIterations) + "; " + loopLimitAdvice(scene, limits.maxLoopIterations);
}

// All buffers are host-visible: together they must fit the largest heap that offers such memory.
std::optional<std::string> heapProblem(const BufferPlan& plan, const DeviceLimits& limits) {
    if (plan.deviceBytes() <= limits.hostVisibleHeapBytes) return std::nullopt;
    return "image " + std::to_string(plan.regionWidth) + "x" + std::to_string(plan.regionHeight) + " needs " +
           bytesText(plan.deviceBytes()) + " of device memory (" + bytesText(plan.sceneBytes) + " scene, " +
           bytesText(plan.tileBytes) + " tiles of " + std::to_string(plan.tileRows) +
           " rows) but the largest host-visible heap has " + bytesText(limits.hostVisibleHeapBytes) +
           "; render a smaller image or pass a smaller --tile-pixels";
}

}  // namespace

BufferPlan planBuffers(const GpuScene& scene, uint32_t regionWidth, uint32_t regionHeight, uint32_t maxTilePixels,
                       const DeviceLimits& limits, PassShape pass) {
    // Pixels per tile; a list of n pixels becomes rows of up to that many entries, one row per tile.
    uint32_t tilePixels = std::max(1u, (maxTilePixels ? maxTilePixels : kDefaultTilePixels) /
                                           std::max(1u, pass.raysPerPixel));
    if (pass.listed) {
        const uint32_t listed = regionWidth;
        regionWidth = std::max(1u, std::min(listed, tilePixels));
        regionHeight = (listed + regionWidth - 1) / regionWidth;
        tilePixels = regionWidth;
    }
    BufferPlan plan;
    plan.problem = loopLimitProblem(scene, limits);
    plan.regionWidth = regionWidth;
    plan.regionHeight = regionHeight;

    plan.buffers = planSceneBuffers(scene);
    for (const PlannedBuffer& b : plan.buffers) {
        plan.sceneBytes += b.bytes;
        if (!plan.problem) plan.problem = sceneArrayProblem(b, limits);
    }

    // Per-tile buffers scale with the tile's pixels; tiles are bands of whole region rows.
    const bool writeAovs = scene.specialization[RT_SPEC_WRITE_AOVS] != 0 && !pass.listed;
    const std::vector<RowScaled> rowScaled = rowScaledBuffers(regionWidth, pass, writeAovs);
    plan.tileRows = tileRowsThatFit(rowScaled, regionWidth, regionHeight, tilePixels, limits, plan);
    plan.tileCount = uint32_t((uint64_t(regionHeight) + plan.tileRows - 1) / plan.tileRows);

    for (const RowScaled& r : rowScaled)
        plan.buffers.push_back(perTileBuffer(r.name, r.binding, r.rowBytes * plan.tileRows));
    plan.buffers.push_back(perTileBuffer("ray counters", RT_BINDING_COUNTERS, sizeof(gpu::RayCounters)));
    // Without AOVs the binding still needs a buffer; one vec4 does.
    if (!writeAovs) plan.buffers.push_back(perTileBuffer("tile AOVs", RT_BINDING_AOVS, sizeof(float[4])));
    // A pass over a region reads no pixel list; one entry does for its binding.
    if (!pass.listed) plan.buffers.push_back(perTileBuffer("pixel list", RT_BINDING_PIXEL_LIST, sizeof(uint32_t)));
    for (const PlannedBuffer& b : plan.buffers)
        if (b.perTile) plan.tileBytes += kTilesInFlight * b.bytes;

    if (!plan.problem) plan.problem = heapProblem(plan, limits);
    return plan;
}

}  // namespace rt
