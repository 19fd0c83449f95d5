// Renders a packed scene on a Vulkan context, one step per function in
// renderer.cpp: upload the scene buffers (once per run, UploadedScene), then
// per pass build the specialized pipeline, create the tiles in flight, and run
// the tile loop (dispatch one tile, wait, read it back) over bands of rows.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>

#include "buffer_plan.h"
#include "aov_files.h"
#include "buffer.h"
#include "context.h"
#include "error.h"
#include "specialize_spirv.h"
#include "gpu_scene.h"
#include "image.h"
#include "pixel_rect.h"

namespace rt::vk {

// What a render finished before a stop request: an image of the region (and
// its AOVs, when the render writes them) whose top `rows` rows are complete;
// a listed pass counts the first `listedPixels` of its list instead.
struct FinishedPart {
    Image image;
    AovImages aovs;
    uint32_t rows = 0;
    uint32_t listedPixels = 0;
};

struct RenderOptions {
    PixelRect region;              // default = the whole image (windowOrWholeImage)
    uint32_t maxTilePixels = 0;    // 0 = kDefaultTilePixels; the device's limits may lower it
    // Fraction done: after each tile and, with countProgress, every few
    // milliseconds from the tiles' own count of finished invocations, on a
    // watcher thread (so a bar moves in fine steps through few tiles, while
    // lavapipe holds the render thread inside vkQueueSubmit for a whole tile).
    // May be called from either thread.
    std::function<void(double)> onProgress;
    bool countProgress = false;
    const std::atomic<bool>* cancel = nullptr;  // checked between tiles
    // When set, a cancelled render first collects its tiles in flight and
    // leaves what it finished here (the rows a render keeps for --continue).
    FinishedPart* finished = nullptr;
    uint32_t samples = 1;          // N: each pixel the mean of N x N camera rays
    // A listed pass: renders only these pixels (y * width + x of the full
    // image, inside region) into *listTarget, an image of the region.
    std::span<const uint32_t> pixelList;
    Image* listTarget = nullptr;
    // A kernel specialized ahead, used by the pass it was made for (specialize_spirv.h).
    const SpecializedKernel* specialized = nullptr;
};

struct RenderStats {
    uint64_t primaryRays = 0, shadowRays = 0, reflectionRays = 0, refractionRays = 0;  // when counting was specialized in
    uint64_t supersampledPixels = 0;  // pixels given N x N camera rays
    double pipelineSeconds = 0;  // shader module + pipeline creation
    double uploadSeconds = 0;    // scene buffers
    double gpuSeconds = 0;       // sum of dispatch times from timestamp queries (or wall clock)
    bool gpuTimeFromTimestamps = false;
    double renderSeconds = 0;    // wall clock of the tile loop, readback included
    double readbackSeconds = 0;  // copying tiles into the image
    uint32_t tiles = 0;
    uint32_t tileRows = 0;           // from the buffer plan
    uint64_t sceneBufferBytes = 0;   // from the buffer plan
    uint64_t tileBufferBytes = 0;    // all per-tile buffers of all tiles in flight
    uint64_t totalRays() const { return primaryRays + shadowRays + reflectionRays + refractionRays; }
};

// options.cancel was set: the render stopped between tiles.
class RenderCancelled : public Error {
public:
    RenderCancelled() : Error(ErrorKind::Cancelled, "interrupted; no image written") {}
};

// The SPIR-V variant for a precision on this device; FailureError if unavailable.
std::span<const uint32_t> renderKernelSpirv(const Context& ctx, Precision precision);
// The same module, unchecked against a device: for specializing it before there is one.
std::span<const uint32_t> renderKernelModule(Precision precision);

// The buffer plan of one pass with these options on this device; its problem,
// when set, says what the device cannot hold (refuseProblem). listedPixels,
// when set, plans a listed pass of that many pixels instead of options'.
BufferPlan planRender(const Context& ctx, const GpuScene& scene, const RenderOptions& options,
                      std::optional<uint32_t> listedPixels = std::nullopt);

// The packed scene's buffers (planSceneBuffers) on the device: uploaded once
// per run and bound by every pass of it (a supersampled render with AOVs, or
// an adaptive one, runs two).
class UploadedScene {
public:
    UploadedScene(const Context& ctx, const GpuScene& scene);
    ~UploadedScene();
    UploadedScene(const UploadedScene&) = delete;
    UploadedScene& operator=(const UploadedScene&) = delete;

    const GpuScene& scene() const { return scene_; }
    const std::vector<Buffer>& buffers() const { return buffers_; }  // in planSceneBuffers' order
    double uploadSeconds() const { return uploadSeconds_; }

private:
    const Context& ctx_;
    const GpuScene& scene_;
    std::vector<Buffer> buffers_;
    double uploadSeconds_ = 0;
};

// One pass over options.region (default: the whole image) under `plan`, the
// pass's planRender (whose problem the caller has refused). When the scene was
// packed with writeAovs, `aovs` (if given) receives the region's AOVs as well.
Image renderPass(const Context& ctx, const UploadedScene& scene, const BufferPlan& plan, const RenderOptions& options,
                 RenderStats& stats, AovImages* aovs = nullptr);

// A render of one pass: plans it (InputError with the plan's problem, before
// anything is uploaded), uploads the scene and renders the pass.
Image render(const Context& ctx, const GpuScene& scene, const RenderOptions& options, RenderStats& stats,
             AovImages* aovs = nullptr);

// The plan's problem, if any, as the error it is: the device cannot hold what
// was asked (InputError), or its memory would pass the file-size limit
// (checkFileSizeLimit, FailureError); found before anything is allocated.
void refuseProblem(const Context& ctx, const BufferPlan& plan);

}  // namespace rt::vk
