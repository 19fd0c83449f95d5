// What identifies a band of a render (a --tile or --region output, or the
// finished rows an interrupted render keeps): the render it belongs to, the
// whole image's size and the window it covers. `raytrace stitch` and
// `--continue` refuse pieces whose identities do not fit together.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "aov_files.h"
#include "pixel_rect.h"
#include "gpu_scene.h"
#include "scene.h"

namespace rt {

// 16 hex digits: FNV-1a over everything that decides the pixels, namely the
// scene as packed for the kernel (geometry, materials, lights, camera, image
// size, depth, methods and their constants, specialized but without a BVH,
// whose presence does not change a pixel), the precision, the samples and the
// adaptive threshold. Two renders with one fingerprint give every pixel the
// same value; any other difference (a moved light, another --epsilon) changes it.
// Read from the render's own packed scene: nothing is packed twice.
std::string renderFingerprint(const GpuScene& packed, const Scene& scene);

struct BandIdentity {
    std::string fingerprint;
    uint32_t fullWidth = 0, fullHeight = 0;
    PixelRect window;
    std::string scene, device;      // as the image description names them
    std::optional<double> seconds;  // the render's time, unless it is left out for reproducible metadata
};

// The identity as EXR string attributes "raytrace:*", and back; InputError
// "FILE: ..." naming the attribute that is missing or malformed.
std::vector<std::pair<std::string, std::string>> bandAttributes(const BandIdentity& identity);
constexpr const char* kBandAttributePrefix = "raytrace:";
BandIdentity bandIdentityOf(const std::vector<std::pair<std::string, std::string>>& attributes,
                            const std::string& file);

// "64x48" and "x0,y0,x1,y1", as messages write them.
std::string sizeText(uint32_t width, uint32_t height);
std::string windowText(const PixelRect& window);

}  // namespace rt
