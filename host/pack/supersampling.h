// Adaptive anti-aliasing's choice of pixels (Whitted 1980: subdivide only
// where neighbours differ), as a pure function of a first pass.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "pixel_rect.h"

namespace rt {

// `rect` grown by one pixel on every side, clipped to the image: the first
// pass must cover it so every pixel of `rect` sees all its neighbours.
PixelRect withNeighbours(PixelRect rect, uint32_t imageWidth, uint32_t imageHeight);

// The pixels of `rect` (y * imageWidth + x, in row order) whose first-pass
// linear colour differs from one of its 4-neighbours' by more than threshold
// in any channel; neighbours outside the image are ignored. firstPass holds
// RGBA floats of `covered`, which must contain withNeighbours(rect).
std::vector<uint32_t> pixelsToSupersample(std::span<const float> firstPass, PixelRect covered, PixelRect rect,
                                          uint32_t imageWidth, uint32_t imageHeight, float threshold);

}  // namespace rt
