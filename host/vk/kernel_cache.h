// A cache on disk of the kernels specialize_spirv.h makes. A render whose
// (kernel, specialization) pair was seen before reads the specialized module
// back instead of running the optimizer again, so the driver gets it as soon
// as the device is up: the optimizer's 25-60 ms leave the start-up
// (docs/bench/attempts.md). llvmpipe keeps a disk cache of its machine code
// the same way; that cache begins where this one ends.
//
// One file per pair, "kernel-<16 hex digits>.spv", in kernelCacheDirectory().
// Its header names what it was made from (a hash of the module as built, of
// the optimizer's version and passes, and every specialization value) and
// holds a hash of its words. A file that disagrees in any field, or is cut
// short, or is no SPIR-V, is a miss and is made again. The cache speeds a
// render up and is never one of its inputs: no failure to read or write it
// fails a render, and the pixels are the optimizer's either way.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <vector>

#include "gpu_scene.h"

namespace rt::vk {

// Where the cache lives: $RAYTRACE_CACHE_DIR, else $XDG_CACHE_HOME/raytrace,
// else $HOME/.cache/raytrace (a variable counts when set and not empty).
// None when $RAYTRACE_CACHE_DISABLE is 1, or when no variable names a place.
// InputError when $RAYTRACE_CACHE_DISABLE is set to anything but 0 or 1.
std::optional<std::filesystem::path> kernelCacheDirectory();

// The most kernels kept (about 60 KB each): storing one more removes the
// least recently used, by the time each file was last written or read.
constexpr size_t kMaxCachedKernels = 64;

// The file that holds the specialized kernel of (module, values).
std::filesystem::path cachedKernelPath(const std::filesystem::path& dir, std::span<const uint32_t> module,
                                       const Specialization& values);

// The cached specialized kernel of (module, values), or nullopt: no file, or
// one that does not hold exactly that kernel whole. A hit marks the file as
// just used. Never throws, except std::bad_alloc.
std::optional<std::vector<uint32_t>> loadCachedKernel(const std::filesystem::path& dir, std::span<const uint32_t> module,
                                                      const Specialization& values);

// Stores `specialized` as the kernel of (module, values): makes `dir` if it
// is missing, writes a temporary beside the file and renames it into place,
// then removes the least recently used files past kMaxCachedKernels (and
// temporaries an hour old, which a killed process left). False where a step
// of the write failed, and then no part of the file is left; never throws,
// except std::bad_alloc. No fsync: a file that a crash cut short fails its
// hash and is a miss.
bool storeCachedKernel(const std::filesystem::path& dir, std::span<const uint32_t> module, const Specialization& values,
                       std::span<const uint32_t> specialized);

}  // namespace rt::vk
