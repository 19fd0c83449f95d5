// A rendered image in linear light and how it is written to disk.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "error.h"

namespace rt {

// Linear RGBA float, row-major, top row first.
struct Image {
    uint32_t width = 0;
    uint32_t height = 0;
    std::vector<float> rgba;

    float* pixel(uint32_t x, uint32_t y) { return &rgba[(size_t(y) * width + x) * 4]; }
    const float* pixel(uint32_t x, uint32_t y) const { return &rgba[(size_t(y) * width + x) * 4]; }
};

// A file that cannot be encoded or written: "PATH: reason".
class ImageError : public FailureError {
public:
    using FailureError::FailureError;
};

// IEC 61966-2-1 sRGB encoding of a linear value clamped to [0, 1], rounded to
// the nearest 8-bit level. NaN encodes as 0.
uint8_t encodeSrgb8(float linear);
// The same mapping by table lookup (no pow per value), for whole images.
uint8_t encodeSrgb8Fast(float linear);

struct WriteOptions {
    int jpegQuality = 95;
    bool exrHalf = false;  // EXR colour channels as half instead of float32 (AOVs stay float32)
    std::string software;  // written as metadata where the format has a place for it
    std::string description;
    std::string dateTime;  // EXIF DateTime "YYYY:MM:DD HH:MM:SS" (exifDateTime in source_date.h)
    // Named string attributes an EXR keeps (a band's identity, band_file.h); other formats have no place.
    std::vector<std::pair<std::string, std::string>> exrAttributes;
};

// How a channel is stored: 8-bit sRGB-encoded, or linear half / float32.
enum class Storage { Srgb8, Half, Float };

// One output file: named channels interleaved, each with its storage. Float
// formats hold linear floats in `values`; 8-bit formats hold only Srgb8
// channels, already encoded, in `srgb8` (the 25 MB of floats a 1080p image
// would need in between cost more than the PNG encode).
struct ImageFile {
    std::filesystem::path path;
    uint32_t width = 0, height = 0;
    std::vector<std::string> channels;
    std::vector<Storage> storage;  // one per channel
    std::vector<float> values;     // float formats: width * height * channels.size()
    std::vector<uint8_t> srgb8;    // 8-bit formats: width * height * channels.size()
};

// The colour file for `path`: RGB, Srgb8 for 8-bit formats (encoded straight
// from the image), else float32 (or half for .exr with options.exrHalf).
ImageFile colorFile(const std::filesystem::path& path, const Image& image, const WriteOptions& options);

// Appends float channels to `file` (of a float format), taking `components`
// (indices into the RGBA of `source`) from every pixel.
void appendChannels(ImageFile& file, const Image& source, const std::vector<std::string>& names,
                    const std::vector<int>& components, Storage storage);

// The extensions OpenImageIO writes for us; 8-bit sRGB for png/jpg/tif/ppm,
// linear float for exr/hdr.
bool isSupportedOutputExtension(const std::filesystem::path& path);
bool isFloatFormat(const std::filesystem::path& path);

// checkWritablePath (atomic_write.h), and an image extension the writers know.
void checkOutputPath(const std::filesystem::path& path);

struct ImageModule;
struct FileBytes;  // atomic_write.h

// Encodes every file in memory (PNG with libpng, the rest with the image
// writer module, which may be null when every file is a PNG), for
// writeFilesAtomically to write all or none. Throws ImageError "PATH: reason"
// when a file cannot be encoded.
std::vector<FileBytes> encodeImageFiles(const std::vector<ImageFile>& files, const WriteOptions& options,
                                        const ImageModule* module);

}  // namespace rt
