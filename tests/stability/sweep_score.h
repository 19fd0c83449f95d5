// Scoring one sweep point of an analytic primitive (sphere, cylinder): the
// device's hit or miss for each ray against the double oracle's, and the
// relative error of t where both hit.
#pragma once

#include <cstddef>
#include <functional>
#include <vector>

#include "stability_csv.h"
#include "test_layout.h"

namespace rt::stability {

// The oracle's answer for one ray.
struct RayTruth {
    bool hit = false;
    bool decidable = true;  // false: rounding of the inputs alone decides it, so the ray is excluded
    double t = 0;           // of the nearest hit, when hit
};

// `row` with its rays, failures, exclusions and t errors filled in from the
// device's `results` for rays whose oracle answers are `truth` (same order).
// A ray fails when hit and miss disagree, or when both hit and `sameHit(i)`
// says the device hit something else (the wrong part of a cylinder). Every
// hit the device reports must carry a finite t, decidable or not.
SweepRow scoreHits(SweepRow row, const std::vector<gpu::TestResult>& results, const std::vector<RayTruth>& truth,
                   const std::function<bool(size_t i)>& sameHit = {});

}  // namespace rt::stability
