// The OpenImageIO encoder (and the decoder `raytrace stitch` reads bands with) lives in its own shared module, raytrace-image.so,
// loaded with dlopen only when a render writes a file other than a PNG (those
// go through libpng, encode_png.h): OpenImageIO pulls in ~260 shared
// libraries, which would otherwise cost every process (even --version) about
// 0.2 s at exec.
#pragma once

#include <cstdint>
#include <filesystem>
#include <future>
#include <string>
#include <vector>

#include "image.h"

namespace rt {

// Encodes `file` in the format its extension names into `bytes`, in memory
// (the caller writes them, checking every step): for 8-bit formats its
// sRGB levels, file.srgb8; for float formats file.values. Returns false and
// sets `error` when the encoder refuses.
using EncodeImageFunction = bool (*)(const ImageFile& file, const WriteOptions& options, std::vector<uint8_t>& bytes,
                                     std::string& error);

// Reads an image file into `file` (every channel as float, its storage as
// written) and its string attributes whose names start with `prefix`. Returns
// false and sets `error` when the file cannot be read.
using DecodeImageFunction = bool (*)(const std::filesystem::path& path, const std::string& prefix, ImageFile& file,
                                     std::vector<std::pair<std::string, std::string>>& attributes, std::string& error);

// What the module exports, by the C name kImageModuleEntry. The version
// changes whenever ImageFile, WriteOptions or the function's signature does,
// so a stale module is refused instead of misread.
struct ImageModuleApi {
    uint32_t version;
    EncodeImageFunction encode;
    DecodeImageFunction decode;
};
constexpr uint32_t kImageModuleVersion = 4;
constexpr const char* kImageModuleEntry = "raytrace_image_module";
constexpr const char* kImageModuleFile = "raytrace-image.so";

// Whether writing these files needs the module (any of them not a PNG).
bool needsImageModule(const std::vector<std::filesystem::path>& outputs);

struct ImageModule {
    std::filesystem::path path;
    EncodeImageFunction encode = nullptr;
    DecodeImageFunction decode = nullptr;
};

// Loads the first of moduleCandidates (module_file.h) that exists. Throws ImageError naming the file:
// missing (every place looked), not loadable (dlerror's reason), or without a
// matching entry point.
ImageModule loadImageModule();

// loadImageModule on a background thread, so that the dynamic linker's work
// overlaps device creation and the render. get() rethrows; like every
// std::async future, destroying it waits for the load, so no thread outlives
// the caller (a process that exits early still waits for the dynamic linker).
std::future<ImageModule> loadImageModuleAsync();

}  // namespace rt
