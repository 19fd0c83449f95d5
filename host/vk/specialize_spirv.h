// The render kernel's SPIR-V with a pass's specialization values written in
// and frozen, and the code they make dead removed (SPIRV-Tools), so that
// lavapipe's front end translates half the module: the showcase's pipeline
// 0.066-0.104 -> 0.039-0.059 s, the same pixels (docs/bench/attempts.md). The
// optimizer takes about as long as it saves, so it runs on a thread of its
// own while the device is created, for the first pass only; every other
// pass, and any failure of the optimizer, takes the module as built.
#pragma once

#include <cstdint>
#include <future>
#include <optional>
#include <span>
#include <vector>

#include "gpu_scene.h"

namespace rt::vk {

class SpecializedKernel {
public:
    SpecializedKernel() = default;
    // Starts specializing `module` (which must outlive this) for `values`.
    SpecializedKernel(std::span<const uint32_t> module, const Specialization& values);

    // What to give the driver for a kernel of `module` specialized with
    // `values`: the specialized module if it was made for exactly these
    // (waiting for it), else `module` itself.
    std::span<const uint32_t> moduleFor(std::span<const uint32_t> module, const Specialization& values) const;

private:
    std::span<const uint32_t> base_;
    Specialization values_{};
    std::shared_future<std::optional<std::vector<uint32_t>>> result_;
};

// The specialization written in by the optimizer alone (exposed for tests):
// nullopt where SPIRV-Tools refuses the module.
std::optional<std::vector<uint32_t>> specializeSpirv(std::span<const uint32_t> module, const Specialization& values);

}  // namespace rt::vk
