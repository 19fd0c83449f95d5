// The part of the image one run renders, from --region x0,y0,x1,y1 or
// --tile i/n, checked against the image size before anything renders.
#pragma once

#include <string>

#include "renderer.h"

namespace rt {

// "x0,y0,x1,y1" in full-image pixels, x1 and y1 exclusive; needs
// 0 <= x0 < x1 <= width and 0 <= y0 < y1 <= height. Throws InputError.
PixelRect parseRegion(const std::string& text, uint32_t width, uint32_t height);

// "i/n": the i-th (0-based, top first) of n horizontal bands, rows
// [floor(i*H/n), floor((i+1)*H/n)), so bands differ by at most one row and
// together cover every row exactly once; needs 0 <= i < n <= height. Throws
// InputError.
PixelRect parseTile(const std::string& text, uint32_t width, uint32_t height);

}  // namespace rt
