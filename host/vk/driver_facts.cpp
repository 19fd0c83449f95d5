#include "driver_facts.h"

#include <limits>
#include <cstdio>
#include <string>

#include <sys/resource.h>
#include <unistd.h>

#include "buffer.h"
#include "buffer_plan.h"
#include "embedded_shaders.h"
#include "error.h"
#include "kernel.h"

namespace rt::vk {

namespace {

// The probe's kernel and buffer, destroyed however the probe ends.
struct ProbeResources {
    const Context& ctx;
    Kernel kernel;
    Buffer ran;
    ~ProbeResources() {
        destroyBuffer(ctx, ran);
        destroyKernel(ctx, kernel);
    }
};

}  // namespace

uint64_t loopIterationLimit(const Context& ctx) {
    if (ctx.info.maxLoopIterations) return *ctx.info.maxLoopIterations;
    const uint32_t asked = uint32_t(kLlvmpipeLoopIterations + 1);
    ProbeResources probe{ctx, {}, {}};
    probe.kernel = createKernel(ctx, {spirv::loop_limit_probe(), {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER}, sizeof(asked)});
    probe.ran = createBuffer(ctx, sizeof(uint32_t), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, BufferUse::Readback);
    bindBuffer(ctx, probe.kernel, 0, 0, probe.ran);
    runOnce(ctx, probe.kernel, 1, 1, &asked, sizeof(asked));
    invalidateForHost(ctx, probe.ran);
    const uint32_t count = *static_cast<const uint32_t*>(probe.ran.mapped);
    if (count == 0 || count > asked)
        throw FailureError("the device ran a loop of " + std::to_string(asked) + " iterations " +
                           std::to_string(count) + " times: its compute results cannot be trusted");
    ctx.info.maxLoopIterations = count == asked ? std::numeric_limits<uint64_t>::max() : count;
    return *ctx.info.maxLoopIterations;
}

bool backsMemoryWithFiles(const DeviceInfo& d) {
    if (d.driverId == VK_DRIVER_ID_MESA_LLVMPIPE) {
        // Measured: 22.3.6 mallocs, 25.0.7 uses memfd; what lies between is taken to.
        unsigned major = 0, minor = 0;
        if (std::sscanf(driverVersionString(d).c_str(), "%u.%u", &major, &minor) != 2) return true;
        return major > 22 || (major == 22 && minor > 3);
    }
    return d.type == VK_PHYSICAL_DEVICE_TYPE_CPU;
}

void checkFileSizeLimit(const Context& ctx, const BufferPlan& plan) {
    rlimit limit{};
    if (getrlimit(RLIMIT_FSIZE, &limit) != 0 || limit.rlim_cur == RLIM_INFINITY) return;
    if (!backsMemoryWithFiles(ctx.info)) return;
    const uint64_t page = uint64_t(sysconf(_SC_PAGESIZE));
    uint64_t bytes = page;
    for (const PlannedBuffer& b : plan.buffers)
        bytes += (b.perTile ? kTilesInFlight : 1) * ((b.bytes + page - 1) / page * page);
    if (bytes <= limit.rlim_cur) return;
    throw FailureError("the file-size limit (ulimit -f) is " + std::to_string(limit.rlim_cur) +
                       " bytes, but the render needs " + std::to_string(bytes) +
                       " bytes of device memory, which its driver (" + ctx.info.driver +
                       ") keeps in a file; raise the limit or render smaller tiles (--tile-pixels)");
}

}  // namespace rt::vk
