// libFuzzer entry point over the whole scene path the CLI runs before Vulkan:
// bytes -> parseScene -> packScene. rt::SceneError is the loader's one way to
// reject input; any other exception, crash, sanitizer report, leak or hang is
// a bug. Each input is read twice, by the text path alone and with the range
// reader of large scenes forced on (object_array_text.h, cut into 1-byte
// ranges on 3 threads): the two must give the same message, or the same
// geometry to the bit and the same warnings.
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "gpu_scene.h"
#include "scene_loader.h"

namespace {

struct Outcome {
    std::optional<rt::LoadedScene> loaded;
    std::string error;
};

Outcome load(std::string_view text, const rt::ObjectArrayOptions& options) {
    Outcome outcome;
    try {
        outcome.loaded = rt::parseScene(text, "fuzz.json", std::filesystem::temp_directory_path(), options);
    } catch (const rt::SceneError& error) {
        outcome.error = error.what();
    }
    return outcome;
}

bool same(float a, float b) { return std::bit_cast<std::uint32_t>(a) == std::bit_cast<std::uint32_t>(b); }
bool same(rt::vec3 a, rt::vec3 b) { return same(a.x, b.x) && same(a.y, b.y) && same(a.z, b.z); }

bool sameGeometry(const rt::Scene& a, const rt::Scene& b) {
    if (a.spheres.size() != b.spheres.size() || a.triangles.size() != b.triangles.size() ||
        a.cylinders.size() != b.cylinders.size() || a.materials.size() != b.materials.size())
        return false;
    for (std::size_t i = 0; i < a.spheres.size(); ++i) {
        const rt::Sphere &x = a.spheres[i], &y = b.spheres[i];
        if (!same(x.center, y.center) || !same(x.radius, y.radius) || x.material != y.material) return false;
    }
    for (std::size_t i = 0; i < a.triangles.size(); ++i) {
        const rt::Triangle &x = a.triangles[i], &y = b.triangles[i];
        if (!same(x.v0, y.v0) || !same(x.v1, y.v1) || !same(x.v2, y.v2) || x.material != y.material ||
            x.normals != y.normals)
            return false;
    }
    for (std::size_t i = 0; i < a.cylinders.size(); ++i) {
        const rt::Cylinder &x = a.cylinders[i], &y = b.cylinders[i];
        if (!same(x.base, y.base) || !same(x.top, y.top) || !same(x.radius, y.radius) || x.caps != y.caps ||
            x.material != y.material)
            return false;
    }
    return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    const Outcome whole = load(text, {SIZE_MAX, 1, 1});
    const Outcome ranges = load(text, {0, 3, 1});
    if (whole.error != ranges.error || bool(whole.loaded) != bool(ranges.loaded)) __builtin_trap();
    if (!whole.loaded) return 0;
    if (!sameGeometry(whole.loaded->scene, ranges.loaded->scene) || whole.loaded->warnings != ranges.loaded->warnings)
        __builtin_trap();
    rt::GpuScene packed = rt::packScene(whole.loaded->scene, rt::PackOptions{});
    // The loader promised a renderable scene; the packer must agree.
    if (packed.width == 0 || packed.height == 0) __builtin_trap();
    return 0;
}
