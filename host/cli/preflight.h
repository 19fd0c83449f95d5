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

// What this process may use: MemAvailable, lowered by a cgroup v2 memory.max
// and by $RAYTRACE_MEMORY_LIMIT_MB (a cap a user or CI job sets on purpose).
// nullopt when none of them is known.
std::optional<AvailableMemory> availableHostMemory();

// Refuses (InputError, with the estimate) an estimate above what is
// available; an unknown availability never refuses.
void checkHostMemory(const MemoryEstimate& estimate, const std::optional<AvailableMemory>& available);

}  // namespace rt
