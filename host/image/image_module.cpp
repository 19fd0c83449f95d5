#include "image_module.h"

#include <algorithm>
#include <system_error>

#include <dlfcn.h>

#include "encode_png.h"

namespace rt {

std::vector<std::filesystem::path> imageModuleCandidates() {
    std::error_code ec;
    std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (ec) return {};
    std::filesystem::path dir = exe.parent_path();
    return {dir / kImageModuleFile, dir.parent_path() / "lib" / "raytrace" / kImageModuleFile};
}

bool needsImageModule(const std::vector<std::filesystem::path>& outputs) {
    return std::any_of(outputs.begin(), outputs.end(), [](const std::filesystem::path& p) { return !isPng(p); });
}

ImageModule loadImageModule() {
    std::vector<std::filesystem::path> candidates = imageModuleCandidates();
    if (candidates.empty()) throw ImageError(std::string(kImageModuleFile) + ": cannot find it: /proc/self/exe is unreadable");
    std::error_code ec;
    auto found = std::find_if(candidates.begin(), candidates.end(),
                              [&](const std::filesystem::path& p) { return std::filesystem::exists(p, ec); });
    if (found == candidates.end())
        throw ImageError(candidates[0].string() + ": image writer module not found (nor " + candidates[1].string() +
                         "); reinstall raytrace");
    ImageModule module;
    module.path = *found;
    // Never unloaded: OpenImageIO keeps global state until exit. Lazy binding
    // saves about a fifth of the load (most of the rest is data relocations).
    void* handle = ::dlopen(module.path.c_str(), RTLD_LAZY | RTLD_LOCAL);
    if (!handle) throw ImageError(module.path.string() + ": cannot load the image writer module: " + ::dlerror());
    using Entry = const ImageModuleApi* (*)();
    auto entry = reinterpret_cast<Entry>(::dlsym(handle, kImageModuleEntry));
    const ImageModuleApi* api = entry ? entry() : nullptr;
    if (!api || api->version != kImageModuleVersion || !api->encode)
        throw ImageError(module.path.string() + ": not a raytrace image writer module of version " +
                         std::to_string(kImageModuleVersion) + " (no matching " + kImageModuleEntry + ")");
    module.encode = api->encode;
    return module;
}

std::future<ImageModule> loadImageModuleAsync() { return std::async(std::launch::async, loadImageModule); }

}  // namespace rt
