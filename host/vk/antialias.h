// Anti-aliasing on top of render(): every pixel the mean of N x N camera rays,
// or adaptively only where a first pass of centre rays shows an edge.
#pragma once

#include <optional>

#include "renderer.h"

namespace rt::vk {

struct Sampling {
    uint32_t samples = 1;             // N per axis
    std::optional<float> threshold;   // adaptive when set (needs samples > 1)
};

// Renders options.region with the given sampling: plans every pass first
// (InputError with a plan's problem, before anything is uploaded), uploads the
// scene once and runs the passes on it; with samples 1 this is render() itself. Adaptive: a first pass of one centre ray per pixel over the
// region and its one-pixel border (clipped to the image), so pixels at a tile
// or region edge see the same neighbours as in the whole image; then one
// listed pass gives the chosen pixels exactly the N x N value a non-adaptive
// render gives them. AOVs always come from the centre ray.
Image renderSampled(const Context& ctx, const GpuScene& scene, const RenderOptions& options, const Sampling& sampling,
                    RenderStats& stats, AovImages* aovs = nullptr);

// The specialization of the first pass renderSampled runs (wantsAovs: it is
// given AOV images), for the kernel to be specialized before the device exists.
Specialization firstPassSpecialization(const GpuScene& scene, const Sampling& sampling, bool countProgress,
                                       bool wantsAovs);

}  // namespace rt::vk
