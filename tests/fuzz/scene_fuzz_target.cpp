// libFuzzer entry point over the whole scene path the CLI runs before Vulkan:
// bytes -> parseScene -> packScene. rt::SceneError is the loader's one way to
// reject input; any other exception, crash, sanitizer report, leak or hang is
// a bug.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string_view>

#include "gpu_scene.h"
#include "scene_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    try {
        rt::LoadedScene loaded = rt::parseScene(text, "fuzz.json", std::filesystem::temp_directory_path());
        rt::GpuScene packed = rt::packScene(loaded.scene, rt::PackOptions{});
        // The loader promised a renderable scene; the packer must agree.
        if (packed.width == 0 || packed.height == 0) __builtin_trap();
    } catch (const rt::SceneError&) {
    }
    return 0;
}
