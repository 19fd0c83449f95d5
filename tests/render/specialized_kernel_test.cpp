// The kernel specialized by SPIRV-Tools before the driver sees it
// (specialize_spirv.h) against the module as built, which the driver
// specializes itself: every scene file of the repository, and the seed
// a third of them with adaptive anti-aliasing, in float32 and float64, render
// the same pixels to the bit; and the module the driver is given is the smaller one only for the
// values it was made for.
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "antialias.h"
#include "gpu_scene.h"
#include "gpu_test_env.h"
#include "renderer.h"
#include "scene_loader.h"
#include "specialize_spirv.h"

namespace rt::test {
namespace {

namespace fs = std::filesystem;

bool samePixels(const Image& a, const Image& b) {
    return a.width == b.width && a.height == b.height && a.rgba.size() == b.rgba.size() &&
           std::memcmp(a.rgba.data(), b.rgba.data(), a.rgba.size() * sizeof(a.rgba[0])) == 0;
}

Image renderOf(const GpuScene& scene, const vk::Sampling& sampling, const vk::SpecializedKernel* specialized) {
    vk::RenderOptions options;
    options.specialized = specialized;
    vk::RenderStats stats;
    return vk::renderSampled(gpuContext(), scene, options, sampling, stats);
}

std::vector<fs::path> sceneFiles() {
    std::vector<fs::path> files;
    for (const fs::path& dir : {fs::path(RT_SCENES_DIR), fs::path(RT_SCENES_DIR) / "stress"})
        for (const auto& entry : fs::directory_iterator(dir))
            if (entry.path().extension() == ".json") files.push_back(entry.path());
    return files;
}

TEST(SpecializedKernel, RendersTheSamePixelsAsTheModuleAsBuilt) {
    int compared = 0, file = 0;
    for (const fs::path& path : sceneFiles()) {
        const bool alsoSampled = file++ % 3 == 0;  // anti-aliased too: a third of the files, for time
        Scene scene = loadSceneFile(path).scene;
        scene.render.width = 64;
        scene.render.height = 36;
        for (const Precision precision : {Precision::Float32, Precision::Float64}) {
            if (precision == Precision::Float64 && !gpuContext().float64Enabled) continue;
            scene.methods.precision = precision;
            const GpuScene packed = packScene(scene, {});
            for (const vk::Sampling sampling : {vk::Sampling{1, std::nullopt}, vk::Sampling{3, 0.05f}}) {
                if (sampling.samples > 1 && !alsoSampled) continue;
                const vk::SpecializedKernel specialized(vk::renderKernelModule(packed.precision),
                                                        vk::firstPassSpecialization(packed, sampling, false, false));
                const Image expected = renderOf(packed, sampling, nullptr);
                EXPECT_TRUE(samePixels(expected, renderOf(packed, sampling, &specialized)))
                    << path << ", " << sampling.samples << " samples, precision " << int(precision);
                ++compared;
            }
        }
    }
    EXPECT_GE(compared, 30);  // 15 files, two precisions, a third of them sampled too
}

TEST(SpecializedKernel, IsSmallerAndGivenOnlyForItsOwnValues) {
    Scene scene = loadSceneFile(fs::path(RT_SCENES_DIR) / "showcase.json").scene;
    const GpuScene packed = packScene(scene, {});
    const std::span<const uint32_t> module = vk::renderKernelModule(packed.precision);
    const Specialization values = vk::firstPassSpecialization(packed, {1, std::nullopt}, false, false);
    const auto frozen = vk::specializeSpirv(module, values);
    ASSERT_TRUE(frozen);
    EXPECT_LT(frozen->size(), module.size() / 2);  // the scene's dead and constant code is gone (about a third is left)
    const vk::SpecializedKernel specialized(module, values);
    EXPECT_EQ(specialized.moduleFor(module, values).size(), frozen->size());
    Specialization other = values;
    other[RT_SPEC_SAMPLES] = 3;
    EXPECT_EQ(specialized.moduleFor(module, other).data(), module.data());  // another pass: the module as built
    EXPECT_EQ(vk::SpecializedKernel().moduleFor(module, values).data(), module.data());
}

}  // namespace
}  // namespace rt::test
