// Facts about the driver that the renderer must not assume, measured on the
// device itself. Every other driver fact (limits, subgroup size, extensions)
// is a property the device reports and is read in listDevices.
#pragma once

#include <cstdint>

#include "buffer_plan.h"
#include "context.h"

namespace rt::vk {

// The loop iterations one invocation may run, all its loops together, before
// the device silently ends them: kLlvmpipeLoopIterations on llvmpipe of Mesa
// 22.3, no limit (UINT64_MAX) on Mesa 25.0 and real
// GPUs. Measured on the first call for a context, by running a one-invocation
// kernel with one loop of kLlvmpipeLoopIterations + 1 iterations and reading
// back how many ran, and kept in ctx.info.maxLoopIterations.
uint64_t loopIterationLimit(const Context& ctx);

// Whether the driver may back device memory with files, so that the process's
// file-size limit (RLIMIT_FSIZE) bounds it: lavapipe of Mesa 25.0 keeps all
// device memory in one memfd that it grows by ftruncate for each allocation,
// a page-rounded size at a time; under a lower limit the ftruncate fails, the
// driver maps the memory anyway and the first touch is a SIGBUS. 22.3 mallocs.
// Keyed to the driver's version: llvmpipe newer than 22.3, or any other CPU
// device, counts.
bool backsMemoryWithFiles(const DeviceInfo& device);

// Throws FailureError (exit 1), before anything is allocated, naming the
// limit and the size, when the plan's device memory (each allocation rounded
// up to a page, plus one page for the driver's own) would pass the file-size
// limit on such a driver.
void checkFileSizeLimit(const Context& ctx, const BufferPlan& plan);

}  // namespace rt::vk
