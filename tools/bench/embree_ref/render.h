// The Whitted ray tree of shaders/raytrace.comp, pixel for pixel, traced by
// Embree: one camera ray through each pixel centre, Phong with one shadow
// feeler per light above the horizon, the mirror child followed at once and
// refracted children on a stack, each child only below max_depth (and above
// min_weight). Rays are counted by kind exactly where the kernel counts them.
#pragma once

#include <cstdint>

#include "embree_scene.h"
#include "image.h"
#include "scene.h"

namespace embree_ref {

// single: rtcIntersect1 / rtcOccluded1, one pixel at a time; packet16: the 16
// pixels of a 4 x 4 tile as one packet, and their shadow feelers and children
// as packets of the lanes that have one (rtcIntersect16 / rtcOccluded16).
enum class TraceMode { Single, Packet16 };

struct RayCounts {
    uint64_t primary = 0, shadow = 0, reflection = 0, refraction = 0;
    uint64_t total() const { return primary + shadow + reflection + refraction; }
    RayCounts& operator+=(const RayCounts& o);
};

struct RenderResult {
    rt::Image image;  // linear RGBA, alpha 1
    RayCounts rays;
    double traceSeconds = 0.0;  // the ray trees of every pixel, on every thread; no scene build
};

RenderResult render(const rt::Scene& scene, const EmbreeScene& accel, TraceMode mode, unsigned threads);

}  // namespace embree_ref
