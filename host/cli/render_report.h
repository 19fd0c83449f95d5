// What a render reports: the one-line summary, --stats for people and
// --stats-json for tools.
#pragma once

#include <filesystem>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "context.h"
#include "gpu_scene.h"
#include "image.h"
#include "renderer.h"

namespace rt {

struct PhaseTimes {
    double load = 0, pack = 0, bvhBuild = 0, device = 0, write = 0, total = 0;
};

struct RenderReport {
    std::string sceneFile;
    std::string outputFile;
    uint32_t width = 0, height = 0;          // of the rendered window
    uint32_t fullWidth = 0, fullHeight = 0;  // of the whole image
    PixelRect region;
    const vk::DeviceInfo* device = nullptr;
    std::optional<unsigned> cpuThreads;      // the threads of a CPU device; none on a GPU
    std::string specialization;
    std::string kernelSource = "none";  // the first pass's kernel: kernelSourceName (specialize_spirv.h)
    vk::RenderStats stats;
    PhaseTimes times;
};

std::string summaryLine(const RenderReport& report);
std::string statsText(const RenderReport& report);
// The image's description metadata: scene, window, device and render time
// (left out when nullopt, so that the metadata is reproducible).
std::string imageDescription(const RenderReport& report, std::optional<double> renderSeconds);
// What an image file says of itself besides its pixels.
struct ImageMetadata {
    std::string description;  // imageDescription
    std::string dateTime;     // exifDateTime
    std::vector<std::pair<std::string, std::string>> exrAttributes;  // bandAttributes (band_identity.h)
};
// The writers' options for it: this program as Software, and how to encode.
WriteOptions writeOptions(int jpegQuality, bool exrHalf, const ImageMetadata& metadata);

// The --stats-json file's bytes, written in one set with the images.
std::vector<uint8_t> statsJsonBytes(const RenderReport& report);

}  // namespace rt
