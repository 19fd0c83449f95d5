// A window of the full image, in pixels: what one run renders (--region,
// --tile), what one pass covers, what adaptive sampling looks at.
#pragma once

#include <cstdint>

namespace rt {

// x1 and y1 exclusive.
struct PixelRect {
    uint32_t x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    uint32_t width() const { return x1 - x0; }
    uint32_t height() const { return y1 - y0; }
};

// The one rule for "whole image": the default window (x1 == 0) means all of
// it; any other window is taken as it is (and checked by its user).
inline PixelRect windowOrWholeImage(PixelRect window, uint32_t imageWidth, uint32_t imageHeight) {
    return window.x1 == 0 ? PixelRect{0, 0, imageWidth, imageHeight} : window;
}

}  // namespace rt
