#include "cpu_threads.h"

#include <cstdlib>
#include <string>

#include <sched.h>
#include <unistd.h>

namespace rt::vk {
namespace {

std::optional<unsigned> threadsFromEnvironment() {
    const char* value = std::getenv("LP_NUM_THREADS");
    if (!value || !*value) return std::nullopt;
    char* end = nullptr;
    unsigned long n = std::strtoul(value, &end, 10);
    if (*end != '\0' || value[0] == '-' || n > kMaxCpuThreads) return std::nullopt;
    return unsigned(n);
}

}  // namespace

unsigned availableCores() {
    cpu_set_t set;
    CPU_ZERO(&set);
    if (sched_getaffinity(0, sizeof set, &set) == 0 && CPU_COUNT(&set) > 0) return unsigned(CPU_COUNT(&set));
    long online = sysconf(_SC_NPROCESSORS_ONLN);
    return online > 0 ? unsigned(online) : 1u;
}

unsigned setCpuDeviceThreads(std::optional<unsigned> requested) {
    if (!requested) requested = threadsFromEnvironment();
    const unsigned threads = requested.value_or(availableCores());
    setenv("LP_NUM_THREADS", std::to_string(threads).c_str(), 1);
    return threads;
}

}  // namespace rt::vk
