#include "specialize_spirv.h"

#include <array>
#include <exception>
#include <string>
#include <system_error>
#include <unordered_map>

#include <spirv-tools/libspirv.h>
#include <spirv-tools/optimizer.hpp>

#include "kernel_cache.h"

namespace rt::vk {
namespace {
// The passes specializeSpirv runs first, in order: a change to them must change this.
constexpr std::string_view kPasses = "set-spec-const-default,freeze-spec-const,fold-spec-const-op,dead-branch,dead-functions";

// Then, over what the specialization left: private variables into SSA
// values, constants propagated through them (conditional constant
// propagation), the branches that makes constant removed, and the code left
// dead. The showcase's kernel 60.8 -> 40.8 KB and lavapipe's pipeline 50 ->
// 32 ms, for 12-16 ms more of the optimizer; the 24 passes of -O up to its
// first instruction simplification made a larger module in 40 ms and saved
// no more (docs/bench/attempts.md). The pixels are the same.
constexpr std::array<std::string_view, 5> kSimplifyFlags = {
    "--private-to-local", "--ssa-rewrite", "--ccp", "--eliminate-dead-branches", "--eliminate-dead-code-aggressive",
};
}  // namespace

std::string_view specializerIdentity() {
    static const std::string identity = [] {
        std::string text(kPasses);
        for (std::string_view flag : kSimplifyFlags) text.append(",").append(flag);
        return text + ";" + spvSoftwareVersionDetailsString();
    }();
    return identity;
}

const char* kernelSourceName(KernelSource source) {
    switch (source) {
        case KernelSource::None: return "none";
        case KernelSource::Made: return "made";
        case KernelSource::Cached: return "cached";
        case KernelSource::Stored: return "stored";
        case KernelSource::NotStored: return "not_stored";
    }
    return "none";
}

std::optional<std::vector<uint32_t>> specializeSpirv(std::span<const uint32_t> module, const Specialization& values) {
    // constant_id i = values[i], as createKernel's map entries say; each a
    // 32-bit value (the kernel's constants are all uint), which the pass
    // writes as the constant's bit pattern whatever its type.
    std::unordered_map<uint32_t, std::vector<uint32_t>> defaults;
    for (uint32_t i = 0; i < values.size(); ++i) defaults[i] = {values[i]};
    spvtools::Optimizer optimizer(SPV_ENV_VULKAN_1_1);
    optimizer.SetMessageConsumer([](spv_message_level_t, const char*, const spv_position_t&, const char*) {});
    optimizer.RegisterPass(spvtools::CreateSetSpecConstantDefaultValuePass(defaults))
        .RegisterPass(spvtools::CreateFreezeSpecConstantValuePass())
        .RegisterPass(spvtools::CreateFoldSpecConstantOpAndCompositePass())
        .RegisterPass(spvtools::CreateDeadBranchElimPass())
        .RegisterPass(spvtools::CreateEliminateDeadFunctionsPass());
    if (!optimizer.RegisterPassesFromFlags(std::vector<std::string>(kSimplifyFlags.begin(), kSimplifyFlags.end())))
        return std::nullopt;
    spvtools::OptimizerOptions options;
    options.set_run_validator(false);  // the module as built is valid; the driver gets it if this fails
    std::vector<uint32_t> out;
    if (!optimizer.Run(module.data(), module.size(), &out, options) || out.empty()) return std::nullopt;
    return out;
}

SpecializedKernel::SpecializedKernel(std::span<const uint32_t> module, const Specialization& values,
                                     std::optional<std::filesystem::path> cacheDir)
    : base_(module), values_(values) {
    try {
        result_ = std::async(std::launch::async, [module, values, cacheDir = std::move(cacheDir)]() -> Result {
                      try {
                          if (cacheDir) {
                              if (auto cached = loadCachedKernel(*cacheDir, module, values))
                                  return {std::move(cached), KernelSource::Cached};
                          }
                          Result made{specializeSpirv(module, values), KernelSource::None};
                          if (made.module)
                              made.source = !cacheDir ? KernelSource::Made
                                            : storeCachedKernel(*cacheDir, module, values, *made.module)
                                                ? KernelSource::Stored
                                                : KernelSource::NotStored;
                          return made;
                      } catch (const std::exception&) {  // out of memory: the module as built does
                          return {};
                      }
                  }).share();
    } catch (const std::system_error&) {  // no thread to be had: the module as built
    }
}

std::span<const uint32_t> SpecializedKernel::moduleFor(std::span<const uint32_t> module,
                                                        const Specialization& values) const {
    if (!result_.valid() || module.data() != base_.data() || module.size() != base_.size() || values != values_)
        return module;
    const std::optional<std::vector<uint32_t>>& specialized = result_.get().module;
    return specialized ? std::span<const uint32_t>(*specialized) : module;
}

KernelSource SpecializedKernel::source() const { return result_.valid() ? result_.get().source : KernelSource::None; }

}  // namespace rt::vk
