#include "antialias.h"

#include <cstring>

#include "supersampling.h"

namespace rt::vk {
namespace {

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

}  // namespace

Image renderSampled(const Context& ctx, const GpuScene& scene, const RenderOptions& options, const Sampling& sampling,
                    RenderStats& stats, AovImages* aovs) {
    const Region region = options.region.x1 == 0 ? Region{0, 0, scene.width, scene.height} : options.region;
    const uint64_t regionPixels = uint64_t(region.width()) * region.height();
    if (sampling.samples <= 1 || !sampling.threshold) {
        // AOVs are the centre rays': a supersampled pass writes none, so a
        // render that wants them takes them from a pass of centre rays first.
        RenderStats centreStats;
        const bool centreAovs = sampling.samples > 1 && aovs && scene.specialization[RT_SPEC_WRITE_AOVS] != 0;
        if (centreAovs) {
            RenderOptions centre = options;
            centre.samples = 1;
            if (options.onProgress) centre.onProgress = [&](double f) { options.onProgress(f / (1.0 + sampling.samples * sampling.samples)); };
            render(ctx, scene, centre, centreStats, aovs);
        }
        RenderOptions pass = options;
        pass.samples = sampling.samples;
        Image image = render(ctx, scene, pass, stats, centreAovs ? nullptr : aovs);
        if (centreAovs) addPass(stats, centreStats);
        stats.supersampledPixels = sampling.samples > 1 ? regionPixels : 0;
        return image;
    }

    // First pass: centre rays over the region and its neighbours.
    const PixelRect rect{region.x0, region.y0, region.x1, region.y1};
    const PixelRect covered = withNeighbours(rect, scene.width, scene.height);
    RenderOptions first = options;
    first.region = {covered.x0, covered.y0, covered.x1, covered.y1};
    first.samples = 1;
    if (options.onProgress) first.onProgress = [&](double f) { options.onProgress(0.5 * f); };
    AovImages coveredAovs;
    Image firstPass = render(ctx, scene, first, stats, aovs ? &coveredAovs : nullptr);
    Image image = crop(firstPass, covered, rect);
    if (aovs && !coveredAovs.normalDepth.rgba.empty()) {
        aovs->normalDepth = crop(coveredAovs.normalDepth, covered, rect);
        aovs->albedo = crop(coveredAovs.albedo, covered, rect);
    }

    // Second pass: N x N rays for the pixels at an edge, into the same image.
    std::vector<uint32_t> chosen =
        pixelsToSupersample(firstPass.rgba, covered, rect, scene.width, scene.height, *sampling.threshold);
    stats.supersampledPixels = chosen.size();
    if (!chosen.empty()) {
        RenderOptions second = options;
        second.samples = sampling.samples;
        second.pixelList = chosen;
        second.listTarget = &image;
        if (options.onProgress) second.onProgress = [&](double f) { options.onProgress(0.5 + 0.5 * f); };
        RenderStats passStats;
        render(ctx, scene, second, passStats);
        addPass(stats, passStats);
    }
    if (options.onProgress) options.onProgress(1.0);
    return image;
}

}  // namespace rt::vk
