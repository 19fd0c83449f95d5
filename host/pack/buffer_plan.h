// Every buffer a render binds, with its size, and the tiling, decided in one
// place from the packed scene, the render window, the tile budget and the
// device's limits, before anything is allocated. The renderer allocates and
// binds exactly this list; the memory preflight and --stats read its totals.
// Pure: the limits are plain numbers (no Vulkan calls), so the checks are
// tested with limits far smaller than any real device's.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "gpu_scene.h"

namespace rt {

// Per-tile pixel budget: small enough that a submit stays far below any GPU
// watchdog and progress updates often, big enough to amortize a submit.
constexpr uint32_t kDefaultTilePixels = 1u << 19;
// Tiles in flight: one rendering while the other is read back.
constexpr uint32_t kTilesInFlight = 2;

// The VkPhysicalDeviceLimits / memory properties the plan is checked against.
struct DeviceLimits {
    uint64_t maxStorageBufferRange = 0;
    uint64_t maxUniformBufferRange = 0;
    uint64_t maxMemoryAllocationSize = 0;
    uint64_t hostVisibleHeapBytes = 0;  // the largest heap holding a host-visible memory type
    uint64_t maxTexelBufferElements = 0;  // texels per texel-buffer view: the scene arrays' limit
    // Loop iterations one invocation may run, all its loops together, as the
    // device was measured to run them (vk/driver_facts.h): llvmpipe of Mesa
    // 22.3 stops every loop of an invocation, silently, once they have
    // iterated kLlvmpipeLoopIterations times; Mesa 25.0 and GPUs have no limit.
    uint64_t maxLoopIterations = UINT64_MAX;
};

// gallivm's LP_MAX_TGSI_LOOP_ITERATIONS (Mesa 22.3): the limit the device probe tests for.
constexpr uint64_t kLlvmpipeLoopIterations = 65535;

// Before a device is chosen: no limit lowers the tiles, so the plan's totals
// bound those of the plan for any device (the host memory preflight uses it).
constexpr DeviceLimits kUnlimitedDevice{UINT64_MAX, UINT64_MAX, UINT64_MAX, UINT64_MAX, UINT64_MAX, UINT64_MAX};

// The most loop iterations one camera ray can take on the flat path (no BVH):
// per node of its ray tree, a loop over every primitive for the nearest hit
// and one per light for its shadow feeler, plus the light loop; nodes: the
// mirror chain's max_depth + 1, or the whole binary tree when a material
// transmits. 0 for a BVH scene, whose walk has no such bound.
// Saturates at UINT64_MAX, which loopIterationsText prints as "more than 2^64".
uint64_t flatLoopIterations(const GpuScene& scene);
std::string loopIterationsText(uint64_t iterations);

// What would bring the scene's ray trees under `limit` loop iterations, as
// advice naming only the options that would: the BVH, a max_depth that fits,
// a number of lights that fits, render.min_weight for a branching tree.
std::string loopLimitAdvice(const GpuScene& scene, uint64_t limit);

// Uniform: the frame parameters; Texel: the scene arrays the kernel reads
// (host_device.h: uniform texel buffers); Storage: what it writes.
enum class BufferKind { Uniform, Texel, Storage };

struct PlannedBuffer {
    const char* name = "";  // as messages and docs name it: "triangles", "tile output"
    uint32_t binding = 0;   // RT_BINDING_*
    BufferKind kind = BufferKind::Storage;
    uint32_t texelBytes = 0;  // Texel: 16 (RGBA32F texels) or 4 (R32_UINT)
    uint64_t elementBytes = 0;
    uint64_t elements = 0;  // what the data holds; an empty array still gets one element
    uint64_t bytes = 0;     // the size to allocate and bind
    std::span<const std::byte> contents;  // scene data to upload; empty for per-tile buffers
    bool perTile = false;                 // one per tile in flight, written by the kernel
};

struct BufferPlan {
    std::vector<PlannedBuffer> buffers;  // scene buffers, then the per-tile ones; one per binding
    uint32_t regionWidth = 0, regionHeight = 0;
    uint32_t tileRows = 0;  // rows of the region per dispatch
    uint32_t tileCount = 0;
    uint64_t sceneBytes = 0;  // all scene buffers
    uint64_t tileBytes = 0;   // all per-tile buffers of all tiles in flight
    uint64_t deviceBytes() const { return sceneBytes + tileBytes; }
    // Why this device cannot run the plan (naming the buffer, its size and the
    // limit); nullopt when every buffer fits.
    std::optional<std::string> problem;
};

// The scene buffers alone, one per array the kernel reads, in the order
// planBuffers lists them: the same for every pass of a render, so uploaded once.
std::vector<PlannedBuffer> planSceneBuffers(const GpuScene& scene);

// writeAovs follows the scene's specialization (RT_SPEC_WRITE_AOVS); a budget
// of 0 means kDefaultTilePixels.
// The work of one pass: camera rays per pixel (N x N when anti-aliasing),
// and whether it renders a list of pixels rather than a region.
struct PassShape {
    uint32_t raysPerPixel = 1;
    bool listed = false;  // the region is then listedPixels wide and 1 high
};

// maxTilePixels (0 = kDefaultTilePixels) bounds camera rays per dispatch:
// a tile holds maxTilePixels / raysPerPixel pixels. A listed pass takes the
// list in runs of that many; its tiles are "rows" of one run each.
BufferPlan planBuffers(const GpuScene& scene, uint32_t regionWidth, uint32_t regionHeight, uint32_t maxTilePixels,
                       const DeviceLimits& limits, PassShape pass = {});

}  // namespace rt
