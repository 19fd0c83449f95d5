// PNG written with libpng directly rather than through OpenImageIO, so that a
// render to .png never loads OpenImageIO's ~260 libraries (~0.2 s of the
// dynamic linker's time, more than a small render takes). It writes the same
// chunks as OpenImageIO 2.4's PNG writer; only the compressed pixel data
// differs (tests/image/png_encode_test.cpp).
#pragma once

#include <cstdint>
#include <vector>

#include "image.h"

namespace rt {

bool isPng(const std::filesystem::path& path);

// Encodes an 8-bit sRGB file (its levels in file.srgb8; grey or RGB: the
// renderer writes no alpha, and OpenImageIO would un-premultiply it) into
// memory. Throws ImageError naming file.path.
std::vector<uint8_t> encodePng(const ImageFile& file, const WriteOptions& options);

}  // namespace rt
