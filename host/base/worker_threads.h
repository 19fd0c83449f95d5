// Threads for work cut into ranges (the scene and OBJ readers, the image
// encoder's sRGB conversion): how many, and running one body per range.
#pragma once

#include <algorithm>
#include <cstddef>
#include <system_error>
#include <thread>
#include <vector>

namespace rt {

// `requested`, or one per core (at most 8) when it is 0.
inline unsigned workerThreads(unsigned requested) {
    return requested != 0 ? requested : std::clamp(std::thread::hardware_concurrency(), 1u, 8u);
}

// Runs body(k) for k in [0, n): 0 on this thread, the rest on threads of their
// own (or here, where none can be had); returns when all have. body must not throw.
template <class Body>
void forEachRange(std::size_t n, Body&& body) {
    std::vector<std::jthread> helpers;
    helpers.reserve(n);
    for (std::size_t k = 1; k < n; ++k) {
        try {
            helpers.emplace_back([&body, k] { body(k); });
        } catch (const std::system_error&) {
            body(k);
        }
    }
    body(0);
}

}  // namespace rt
