#include "image_module.h"

#include <algorithm>

#include "encode_png.h"
#include "module_file.h"

namespace rt {

bool needsImageModule(const std::vector<std::filesystem::path>& outputs) {
    return std::any_of(outputs.begin(), outputs.end(), [](const std::filesystem::path& p) { return !isPng(p); });
}

ImageModule loadImageModule() {
    const OpenedModule opened = openModule(kImageModuleFile, "image writer module", kImageModuleEntry, kImageModuleVersion);
    const auto* api = static_cast<const ImageModuleApi*>(opened.api);
    if (!api || !api->encode || !api->decode)
        throw ImageError(api ? opened.path.string() + ": the image writer module has no encoder or decoder"
                             : opened.error);
    return ImageModule{opened.path, api->encode, api->decode};
}

std::future<ImageModule> loadImageModuleAsync() { return std::async(std::launch::async, loadImageModule); }

}  // namespace rt
