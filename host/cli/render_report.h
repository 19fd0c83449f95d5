// What a render reports: the one-line summary, --stats for people and
// --stats-json for tools.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "context.h"
#include "gpu_scene.h"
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
    std::string specialization;
    vk::RenderStats stats;
    PhaseTimes times;
};

std::string summaryLine(const RenderReport& report);
std::string statsText(const RenderReport& report);
// The image's description metadata: scene, window, device and render time
// (left out when nullopt, so that the metadata is reproducible).
std::string imageDescription(const RenderReport& report, std::optional<double> renderSeconds);
// Replaces the file atomically like the images; throws FileError "PATH: <strerror text>".
void writeStatsJson(const std::filesystem::path& path, const RenderReport& report);

}  // namespace rt
