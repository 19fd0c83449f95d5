#include "render_window.h"

#include <charconv>
#include <vector>

namespace rt {
namespace {

// Splits on `separator` into non-negative integers; false on anything else.
bool parseUnsignedList(const std::string& text, char separator, std::vector<uint64_t>& values) {
    values.clear();
    size_t pos = 0;
    while (true) {
        size_t end = text.find(separator, pos);
        std::string part = text.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
        uint64_t v = 0;
        auto [ptr, ec] = std::from_chars(part.data(), part.data() + part.size(), v);
        if (part.empty() || ec != std::errc() || ptr != part.data() + part.size()) return false;
        values.push_back(v);
        if (end == std::string::npos) return true;
        pos = end + 1;
    }
}

std::string sizeText(uint32_t width, uint32_t height) {
    return std::to_string(width) + "x" + std::to_string(height);
}

}  // namespace

PixelRect parseRegion(const std::string& text, uint32_t width, uint32_t height) {
    std::vector<uint64_t> v;
    if (!parseUnsignedList(text, ',', v) || v.size() != 4)
        throw InputError("--region \"" + text + "\": expected x0,y0,x1,y1 (four non-negative integers)");
    if (!(v[0] < v[2] && v[2] <= width && v[1] < v[3] && v[3] <= height))
        throw InputError("--region " + text + ": needs 0 <= x0 < x1 <= " + std::to_string(width) +
                         " and 0 <= y0 < y1 <= " + std::to_string(height) + " for a " + sizeText(width, height) +
                         " image (x1, y1 exclusive)");
    return PixelRect{uint32_t(v[0]), uint32_t(v[1]), uint32_t(v[2]), uint32_t(v[3])};
}

PixelRect parseTile(const std::string& text, uint32_t width, uint32_t height) {
    std::vector<uint64_t> v;
    if (!parseUnsignedList(text, '/', v) || v.size() != 2)
        throw InputError("--tile \"" + text + "\": expected i/n, e.g. 0/4 for the top of four bands");
    uint64_t i = v[0], n = v[1];
    if (!(n >= 1 && n <= height && i < n))
        throw InputError("--tile " + text + ": needs 0 <= i < n <= " + std::to_string(height) + " (the image height)");
    return PixelRect{0, uint32_t(i * height / n), width, uint32_t((i + 1) * height / n)};
}

}  // namespace rt
