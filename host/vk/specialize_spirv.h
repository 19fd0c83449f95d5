// The render kernel's SPIR-V with a pass's specialization values written in
// and frozen, and the code they make dead or constant removed (SPIRV-Tools),
// so that lavapipe's front end translates a third of the module: the
// showcase's 124 KB -> 41 KB, its pipeline 0.066-0.104 -> about 0.032 s, the
// same pixels (docs/bench/attempts.md). The optimizer takes about as long as
// it saves, so it runs on a thread of its own while the device is created,
// for the first pass only; every other pass, and any failure of the
// optimizer, takes the module as built. With a cache directory
// (kernel_cache.h) a kernel made before is read back instead.
#pragma once

#include <cstdint>
#include <filesystem>
#include <future>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "gpu_scene.h"

namespace rt::vk {

// Where a specialized kernel came from.
enum class KernelSource {
    None,      // not specialized (none asked for, or the optimizer refused): the module as built
    Made,      // made by the optimizer, no cache
    Cached,    // read from the cache
    Stored,    // made, and stored in the cache
    NotStored, // made, but the cache could not be written
};
const char* kernelSourceName(KernelSource source);  // "none", "made", "cached", "stored", "not_stored"

class SpecializedKernel {
public:
    SpecializedKernel() = default;
    // Starts specializing `module` (which must outlive this) for `values`,
    // through the cache in `cacheDir` when there is one.
    SpecializedKernel(std::span<const uint32_t> module, const Specialization& values,
                      std::optional<std::filesystem::path> cacheDir = std::nullopt);

    // What to give the driver for a kernel of `module` specialized with
    // `values`: the specialized module if it was made for exactly these
    // (waiting for it), else `module` itself.
    std::span<const uint32_t> moduleFor(std::span<const uint32_t> module, const Specialization& values) const;

    // Where the kernel came from (waiting for it).
    KernelSource source() const;

private:
    struct Result {
        std::optional<std::vector<uint32_t>> module;
        KernelSource source = KernelSource::None;
    };
    std::span<const uint32_t> base_;
    Specialization values_{};
    std::shared_future<Result> result_;
};

// The specialization written in by the optimizer alone (exposed for tests):
// nullopt where SPIRV-Tools refuses the module.
std::optional<std::vector<uint32_t>> specializeSpirv(std::span<const uint32_t> module, const Specialization& values);

// What specializeSpirv's output depends on besides its arguments: SPIRV-Tools'
// version and the passes run, for the cache's key.
std::string_view specializerIdentity();

}  // namespace rt::vk
