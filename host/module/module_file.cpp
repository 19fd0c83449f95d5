#include "module_file.h"

#include <algorithm>
#include <system_error>

#include <dlfcn.h>

namespace rt {

std::vector<std::filesystem::path> moduleCandidates(const std::string& fileName) {
    std::error_code ec;
    std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (ec) return {};
    std::filesystem::path dir = exe.parent_path();
    return {dir / fileName, dir.parent_path() / "lib" / "raytrace" / fileName};
}

OpenedModule openModule(const std::string& fileName, const std::string& what, const char* entry, uint32_t version) {
    OpenedModule module;
    const std::vector<std::filesystem::path> candidates = moduleCandidates(fileName);
    if (candidates.empty()) {
        module.error = fileName + ": cannot find it: /proc/self/exe is unreadable";
        return module;
    }
    std::error_code ec;
    auto found = std::find_if(candidates.begin(), candidates.end(),
                              [&](const std::filesystem::path& p) { return std::filesystem::exists(p, ec); });
    if (found == candidates.end()) {
        module.error = candidates[0].string() + ": " + what + " not found (nor " + candidates[1].string() +
                       "); reinstall raytrace";
        return module;
    }
    module.path = *found;
    // Never unloaded: the libraries behind them keep global state until exit.
    // Lazy binding saves about a fifth of the load (most of the rest is data
    // relocations).
    void* handle = ::dlopen(module.path.c_str(), RTLD_LAZY | RTLD_LOCAL);
    if (!handle) {
        module.error = module.path.string() + ": cannot load the " + what + ": " + ::dlerror();
        return module;
    }
    using Entry = const void* (*)();
    auto function = reinterpret_cast<Entry>(::dlsym(handle, entry));
    const void* api = function ? function() : nullptr;
    if (!api || *static_cast<const uint32_t*>(api) != version) {
        module.error = module.path.string() + ": not a raytrace " + what + " of version " + std::to_string(version) +
                       " (no matching " + entry + ")";
        return module;
    }
    module.api = api;
    return module;
}

}  // namespace rt
