// The number of CPU threads a software Vulkan device renders with. lavapipe
// (llvmpipe) reads it from $LP_NUM_THREADS once, when the instance enumerates
// its device, so it is set before any Vulkan call and before any other thread
// starts (setenv is not thread-safe). A GPU ignores it.
#pragma once

#include <optional>

namespace rt::vk {

// --threads' limit, far above any machine's cores.
constexpr unsigned kMaxCpuThreads = 1024;

// The cores this process may run on (its CPU affinity: all of them, or what
// taskset, a container or Slurm's --cpus-per-task left it).
unsigned availableCores();

// Sets $LP_NUM_THREADS for the device about to be created and returns the
// number: `requested` (--threads) if given, else an $LP_NUM_THREADS the user
// already set (a whole number), else availableCores().
unsigned setCpuDeviceThreads(std::optional<unsigned> requested);

}  // namespace rt::vk
