#include "supersampling.h"

#include <algorithm>
#include <cmath>

namespace rt {

PixelRect withNeighbours(PixelRect rect, uint32_t imageWidth, uint32_t imageHeight) {
    return {rect.x0 > 0 ? rect.x0 - 1 : 0, rect.y0 > 0 ? rect.y0 - 1 : 0, std::min(rect.x1 + 1, imageWidth),
            std::min(rect.y1 + 1, imageHeight)};
}

std::vector<uint32_t> pixelsToSupersample(std::span<const float> firstPass, PixelRect covered, PixelRect rect,
                                          uint32_t imageWidth, uint32_t imageHeight, float threshold) {
    auto colour = [&](uint32_t x, uint32_t y) {
        return firstPass.data() + (size_t(y - covered.y0) * covered.width() + (x - covered.x0)) * 4;
    };
    auto differs = [&](const float* a, const float* b) {
        for (int c = 0; c < 3; ++c)
            if (std::abs(a[c] - b[c]) > threshold) return true;
        return false;
    };
    std::vector<uint32_t> chosen;
    for (uint32_t y = rect.y0; y < rect.y1; ++y) {
        for (uint32_t x = rect.x0; x < rect.x1; ++x) {
            const float* c = colour(x, y);
            bool edge = (x > 0 && differs(c, colour(x - 1, y))) || (x + 1 < imageWidth && differs(c, colour(x + 1, y))) ||
                        (y > 0 && differs(c, colour(x, y - 1))) || (y + 1 < imageHeight && differs(c, colour(x, y + 1)));
            if (edge) chosen.push_back(y * imageWidth + x);
        }
    }
    return chosen;
}

}  // namespace rt
