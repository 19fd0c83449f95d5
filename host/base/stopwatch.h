// Seconds on the steady clock since a start, for the phase times a render
// reports (--stats): load, pack, BVH build, pipeline, upload, tiles, write.
#pragma once

#include <chrono>

namespace rt {

using Clock = std::chrono::steady_clock;

inline double secondsSince(Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace rt
