// Adaptive anti-aliasing's choice of pixels (Whitted 1980: subdivide only
// where neighbours differ), as a pure function of a first pass.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace rt {

// A window of the full image, x1 and y1 exclusive.
struct PixelRect {
    uint32_t x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    uint32_t width() const { return x1 - x0; }
    uint32_t height() const { return y1 - y0; }
};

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
