#include "antialias.h"

#include <cstring>

#include "supersampling.h"
#include "tile_loop.h"

namespace rt::vk {
namespace {

bool isAdaptive(const Sampling& sampling) { return sampling.samples > 1 && sampling.threshold; }

// AOVs are the centre rays': a supersampled pass writes none, so a render
// that wants them takes them from a pass of centre rays first.
bool centreAovsFirst(const GpuScene& scene, const Sampling& sampling, bool wantsAovs) {
    return !isAdaptive(sampling) && sampling.samples > 1 && wantsAovs && scene.specialization[RT_SPEC_WRITE_AOVS] != 0;
}

// Sums the work of a second pass into the first's statistics.
void addPass(RenderStats& into, const RenderStats& pass) {
    into.primaryRays += pass.primaryRays;
    into.shadowRays += pass.shadowRays;
    into.reflectionRays += pass.reflectionRays;
    into.refractionRays += pass.refractionRays;
    into.pipelineSeconds += pass.pipelineSeconds;
    into.uploadSeconds += pass.uploadSeconds;
    into.gpuSeconds += pass.gpuSeconds;
    into.renderSeconds += pass.renderSeconds;
    into.readbackSeconds += pass.readbackSeconds;
    into.tiles += pass.tiles;
    into.tileBufferBytes = std::max(into.tileBufferBytes, pass.tileBufferBytes);
}

// The rows and columns of `inner` out of an image covering `outer`.
Image crop(const Image& image, PixelRect outer, PixelRect inner) {
    Image out;
    out.width = inner.width();
    out.height = inner.height();
    out.rgba.resize(size_t(out.width) * out.height * 4);
    for (uint32_t y = 0; y < out.height; ++y)
        std::memcpy(out.pixel(0, y), image.pixel(inner.x0 - outer.x0, inner.y0 + y - outer.y0), size_t(out.width) * 16);
    return out;
}

// Runs `pass`; if a stop request cancels it, `keep` records what the render
// keeps before the cancellation goes on up.
template <class Keep, class Pass>
void cancelled(Keep keep, Pass pass) {
    try {
        pass();
    } catch (const RenderCancelled&) {
        keep();
        throw;
    }
}

}  // namespace

Specialization firstPassSpecialization(const GpuScene& scene, const Sampling& sampling, bool countProgress,
                                       bool wantsAovs) {
    const bool centreFirst = isAdaptive(sampling) || centreAovsFirst(scene, sampling, wantsAovs);
    return passSpecialization(scene, Pass{centreFirst ? 1u : sampling.samples, {}, countProgress});
}

Image renderSampled(const Context& ctx, const GpuScene& scene, const RenderOptions& options, const Sampling& sampling,
                    RenderStats& stats, AovImages* aovs) {
    const PixelRect region = windowOrWholeImage(options.region, scene.width, scene.height);
    const uint64_t regionPixels = uint64_t(region.width()) * region.height();
    const bool adaptive = isAdaptive(sampling);
    const bool centreAovs = centreAovsFirst(scene, sampling, aovs != nullptr);
    const PixelRect covered = withNeighbours(region, scene.width, scene.height);

    // The passes, each planned before any renders, so that what the device
    // cannot hold is refused before anything is uploaded. An adaptive
    // render's listed pass is planned for the worst case, every pixel of the
    // region, and rendered under the plan of the pixels it lists.
    RenderOptions centre = options;  // the pass of centre rays: AOVs, or an adaptive render's first pass
    centre.samples = 1;
    if (adaptive) centre.region = covered;
    RenderOptions sampled = options;  // N x N rays per pixel: of the region, or of the listed pixels
    sampled.samples = sampling.samples;
    const BufferPlan centrePlan = planRender(ctx, scene, centre);
    const BufferPlan sampledPlan =
        planRender(ctx, scene, sampled, adaptive ? std::optional<uint32_t>(uint32_t(regionPixels)) : std::nullopt);
    if (adaptive || centreAovs) refuseProblem(ctx, centrePlan);
    refuseProblem(ctx, sampledPlan);

    const UploadedScene uploaded(ctx, scene);
    stats.uploadSeconds = uploaded.uploadSeconds();
    // A stop request keeps only rows that every pass has finished: none in a
    // first pass whose rows a second pass has yet to complete.
    FinishedPart* const finished = options.finished;
    centre.finished = nullptr;
    auto keepNothing = [&] {
        if (finished) finished->rows = 0;
    };
    if (!adaptive) {
        RenderStats centreStats;
        if (centreAovs) {
            if (options.onProgress) centre.onProgress = [&](double f) { options.onProgress(f / (1.0 + sampling.samples * sampling.samples)); };
            cancelled(keepNothing, [&] { renderPass(ctx, uploaded, centrePlan, centre, centreStats, aovs); });
        }
        Image image;
        cancelled(
            [&] {
                if (finished && centreAovs) finished->aovs = *aovs;
            },
            [&] { image = renderPass(ctx, uploaded, sampledPlan, sampled, stats, centreAovs ? nullptr : aovs); });
        if (centreAovs) addPass(stats, centreStats);
        stats.supersampledPixels = sampling.samples > 1 ? regionPixels : 0;
        return image;
    }

    // First pass: centre rays over the region and its neighbours.
    if (options.onProgress) centre.onProgress = [&](double f) { options.onProgress(0.5 * f); };
    AovImages coveredAovs;
    Image firstPass;
    cancelled(keepNothing,
              [&] { firstPass = renderPass(ctx, uploaded, centrePlan, centre, stats, aovs ? &coveredAovs : nullptr); });
    Image image = crop(firstPass, covered, region);
    if (aovs && !coveredAovs.normalDepth.rgba.empty()) {
        aovs->normalDepth = crop(coveredAovs.normalDepth, covered, region);
        aovs->albedo = crop(coveredAovs.albedo, covered, region);
    }

    // Second pass: N x N rays for the pixels at an edge, into the same image.
    std::vector<uint32_t> chosen =
        pixelsToSupersample(firstPass.rgba, covered, region, scene.width, scene.height, *sampling.threshold);
    stats.supersampledPixels = chosen.size();
    if (!chosen.empty()) {
        sampled.pixelList = chosen;
        sampled.listTarget = &image;
        if (options.onProgress) sampled.onProgress = [&](double f) { options.onProgress(0.5 + 0.5 * f); };
        RenderStats passStats;
        FinishedPart listed;
        sampled.finished = finished ? &listed : nullptr;
        // The list runs row by row: the rows above its first unfinished pixel are complete.
        auto keepRowsAbove = [&] {
            if (!finished) return;
            finished->rows = listed.listedPixels < chosen.size()
                                 ? chosen[listed.listedPixels] / scene.width - region.y0
                                 : region.height();
            finished->image = std::move(image);
            if (aovs) finished->aovs = *aovs;
        };
        cancelled(keepRowsAbove, [&] { renderPass(ctx, uploaded, planRender(ctx, scene, sampled), sampled, passStats); });
        addPass(stats, passStats);
    }
    if (options.onProgress) options.onProgress(1.0);
    return image;
}

}  // namespace rt::vk
