// Host memory a render will need, estimated from the buffer plan before
// anything large is allocated, so that an image the machine cannot hold is
// refused up front (exit 2, with the estimate) instead of failing or swapping
// halfway through. The device's own limits are the plan's check (buffer_plan.h).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "buffer_plan.h"

namespace rt {

struct MemoryEstimate {
    uint32_t width = 0, height = 0;  // of the rendered window
    uint64_t imageBytes = 0;   // the RGBA float images the tiles are read back into (colour, AOVs)
    uint64_t encodeBytes = 0;  // the copies the image writer converts them to (float or 8-bit)
    uint64_t bufferBytes = 0;  // every buffer of the plan (host-visible, so host memory on lavapipe)
    uint64_t hostBytes() const { return imageBytes + encodeBytes + bufferBytes; }
};

// floatOutput: the colour is written as float (EXR, HDR); aovs: the AOV images
// are read back and written too (float32, at most seven channels).
MemoryEstimate estimateRenderMemory(const BufferPlan& plan, bool floatOutput, bool aovs);

struct AvailableMemory {
    uint64_t bytes = 0;
    std::string source;  // where the number came from, for the message
};

// The "MemAvailable:" line of /proc/meminfo text, in bytes.
std::optional<uint64_t> parseMemAvailable(std::string_view meminfo);

// A cgroup v2 group's headroom from its memory.max and memory.current texts
// and its memory.stat: the limit less what the group holds that the kernel
// cannot simply drop, its inactive file pages (page cache) being reclaimable.
// memory.current alone counts the whole page cache, so after a build or a few
// large writes it nears memory.max and refused renders that fit. nullopt for
// "max" (no limit) or text that is no number.
std::optional<uint64_t> cgroupHeadroomOf(std::string_view max, std::string_view current, std::string_view stat);

// What this process may use: MemAvailable, lowered by a cgroup v2 memory.max
// and by $RAYTRACE_MEMORY_LIMIT_MB (a cap a user or CI job sets on purpose;
// InputError unless a positive whole number). nullopt when none of them is known.
std::optional<AvailableMemory> availableHostMemory();

constexpr const char* kMemoryLimitVariable = "RAYTRACE_MEMORY_LIMIT_MB";

// Refuses (InputError, with the estimate) an estimate above what is
// available; an unknown availability never refuses.
void checkHostMemory(const MemoryEstimate& estimate, const std::optional<AvailableMemory>& available);

// Under an address-space cap (RLIMIT_AS, `ulimit -v`), Mesa 22.3's lavapipe
// dereferences the NULL of a failed allocation (SIGSEGV at address 0x10, in
// vkCreateComputePipelines or its worker threads) instead of returning
// VK_ERROR_OUT_OF_HOST_MEMORY. It is no race: PNG renders, which load no
// module, crashed too. So under a cap each driver step first checks that the
// cap leaves it room, and the steps run one at a time (the image writer
// module, whose ~260 libraries map ~350 MB, loads before the compile, not
// during it); without the room the run ends as out of memory (exit 1).
// The room, measured with /proc/self/status VmSize on lavapipe (Mesa 22.3.6,
// LLVM 15, 2 CPUs): creating the device grew it by 290 MB with one llvmpipe
// thread and 433 MB with two; compiling mesh_knot's kernel by 60-100 MB;
// loading the module and writing an EXR with it by 520 MB.
constexpr uint64_t kDeviceAddressSpaceBase = uint64_t(160) << 20;
constexpr uint64_t kDeviceAddressSpacePerThread = uint64_t(144) << 20;
constexpr uint64_t kCompileAddressSpace = uint64_t(192) << 20;
constexpr uint64_t kImageModuleAddressSpace = uint64_t(640) << 20;

bool addressSpaceCapped();
// For creating the Vulkan device: the base plus one share per llvmpipe thread.
uint64_t deviceCreationAddressSpace();
// Throws FailureError "out of memory: ..." naming forWhat when a cap leaves
// less than `bytes` of address space; does nothing without a cap.
void requireAddressSpace(uint64_t bytes, std::string_view forWhat);

}  // namespace rt
