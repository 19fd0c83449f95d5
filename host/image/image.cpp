#include "image.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <system_error>

#include <unistd.h>

#include "atomic_write.h"
#include "encode_png.h"
#include "file_extension.h"
#include "image_module.h"
#include "worker_threads.h"

namespace rt {

uint8_t encodeSrgb8(float linear) {
    if (!(linear > 0.0f)) return 0;  // also NaN
    if (linear >= 1.0f) return 255;
    double x = linear;
    double encoded = x < 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1.0 / 2.4) - 0.055;
    return uint8_t(std::lround(encoded * 255.0));
}

namespace {

// thresholds[k] is the smallest float that encodeSrgb8 maps above level k,
// found by bisection over float bit patterns (the map is monotonic). A float
// in (0, 1) then finds its level without a pow: its top bits (exponent and 8
// mantissa bits, a bucket 1/256 of an octave wide) index the level of the
// bucket's first float, and the thresholds inside the bucket step it up. A
// bucket spans under half a level where the curve is a power and under 0.04
// on the linear segment, so it steps up at most once; a binary
// search of the 255 thresholds per value took twice as long as the PNG
// encode of a 1080p image.
struct SrgbTable {
    static constexpr int kBucketShift = 15;
    static constexpr uint32_t kOne = 0x3F800000u;  // bits of 1.0f
    std::array<float, 256> thresholds;             // [255] = 1.0f, which maps to 255
    std::vector<uint8_t> bucketLevel = std::vector<uint8_t>(kOne >> kBucketShift);
    SrgbTable() {
        for (int k = 0; k < 255; ++k) {
            uint32_t lo = 0, hi = kOne;
            while (lo < hi) {
                uint32_t mid = lo + (hi - lo) / 2;
                if (encodeSrgb8(std::bit_cast<float>(mid)) > k) hi = mid;
                else lo = mid + 1;
            }
            thresholds[k] = std::bit_cast<float>(lo);
        }
        thresholds[255] = 1.0f;
        for (uint32_t b = 0; b < bucketLevel.size(); ++b) {
            float first = std::bit_cast<float>(b << kBucketShift);
            bucketLevel[b] = uint8_t(std::upper_bound(thresholds.begin(), thresholds.end() - 1, first) -
                                     thresholds.begin());
        }
    }
};

const SrgbTable& srgbTable() {
    static const SrgbTable table;
    return table;
}

// encodeSrgb8Fast with the table at hand. A bucket spans under half a level,
// so its first float's level is at most one threshold short: one step without
// a branch does it (the table tests check every bucket's edges), and the loop
// after it, which never runs, keeps the answer exact should a bucket hold more.
inline uint8_t encodeSrgb8With(const SrgbTable& table, float linear) {
    if (!(linear > 0.0f)) return 0;  // also NaN
    if (linear >= 1.0f) return 255;
    uint32_t level = table.bucketLevel[std::bit_cast<uint32_t>(linear) >> SrgbTable::kBucketShift];
    level += uint32_t(linear >= table.thresholds[level]);
    while (linear >= table.thresholds[level]) ++level;
    return uint8_t(level);
}

}  // namespace

uint8_t encodeSrgb8Fast(float linear) { return encodeSrgb8With(srgbTable(), linear); }

namespace {

// Runs body(begin, end) over `count` items cut into one range per core, each
// range at least kMinRange long (a 1080p image's 2 M pixels split in two;
// a thumbnail stays on this thread).
template <class Body>
void inRanges(size_t count, Body&& body) {
    constexpr size_t kMinRange = size_t(1) << 18;
    const size_t n = std::clamp<size_t>(count / kMinRange, 1, workerThreads(0));
    forEachRange(n, [&](size_t k) { body(count * k / n, count * (k + 1) / n); });
}

}  // namespace

bool isSupportedOutputExtension(const std::filesystem::path& path) {
    static const char* known[] = {".png", ".jpg", ".jpeg", ".tif", ".tiff", ".ppm", ".exr", ".hdr"};
    std::string ext = lowerExtension(path);
    return std::any_of(std::begin(known), std::end(known), [&](const char* k) { return ext == k; });
}

bool isFloatFormat(const std::filesystem::path& path) {
    std::string ext = lowerExtension(path);
    return ext == ".exr" || ext == ".hdr";
}

void checkOutputPath(const std::filesystem::path& path) {
    checkWritablePath(path);
    if (!isSupportedOutputExtension(path))
        throw InputError(path.string() + ": unsupported output extension \"" + path.extension().string() +
                         "\"; use .png, .jpg, .tif, .ppm, .exr or .hdr");
}

ImageFile colorFile(const std::filesystem::path& path, const Image& image, const WriteOptions& options) {
    ImageFile file;
    file.path = path;
    file.width = image.width;
    file.height = image.height;
    if (!isFloatFormat(path)) {
        file.channels = {"R", "G", "B"};
        file.storage.assign(3, Storage::Srgb8);
        file.srgb8.resize(size_t(file.width) * file.height * 3);
        const float* rgba = image.rgba.data();
        uint8_t* rgb = file.srgb8.data();
        const SrgbTable& table = srgbTable();
        inRanges(size_t(file.width) * file.height, [&](size_t begin, size_t end) {
            for (size_t i = begin; i < end; ++i)
                for (size_t c = 0; c < 3; ++c) rgb[i * 3 + c] = encodeSrgb8With(table, rgba[i * 4 + c]);
        });
        return file;
    }
    const Storage storage = options.exrHalf && lowerExtension(path) == ".exr" ? Storage::Half : Storage::Float;
    appendChannels(file, image, {"R", "G", "B"}, {0, 1, 2}, storage);
    return file;
}

void appendChannels(ImageFile& file, const Image& source, const std::vector<std::string>& names,
                    const std::vector<int>& components, Storage storage) {
    const size_t pixels = size_t(file.width) * file.height;
    const size_t oldCount = file.channels.size(), added = names.size(), newCount = oldCount + added;
    std::vector<float> values(pixels * newCount);
    const float* oldValues = file.values.data();
    const float* rgba = source.rgba.data();
    const int* from = components.data();
    float* to = values.data();
    inRanges(pixels, [&](size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i) {
            float* out = to + i * newCount;
            for (size_t c = 0; c < oldCount; ++c) out[c] = oldValues[i * oldCount + c];
            for (size_t c = 0; c < added; ++c) out[oldCount + c] = rgba[i * 4 + size_t(from[c])];
        }
    });
    file.values = std::move(values);
    file.channels.insert(file.channels.end(), names.begin(), names.end());
    file.storage.insert(file.storage.end(), names.size(), storage);
}

std::vector<FileBytes> encodeImageFiles(const std::vector<ImageFile>& files, const WriteOptions& options,
                                        const ImageModule* module) {
    std::vector<FileBytes> encoded;
    for (const ImageFile& file : files) {
        if (!isSupportedOutputExtension(file.path)) throw ImageError(file.path.string() + ": unsupported output extension");
        if (isFloatFormat(file.path) != file.srgb8.empty())
            throw BugError(file.path.string() + ": an 8-bit format takes sRGB levels, a float format floats");
        FileBytes out{file.path, {}};
        if (isPng(file.path)) {
            out.bytes = encodePng(file, options);
        } else {
            if (!module) throw ImageError(file.path.string() + ": the image writer module was not loaded");
            std::string error;
            if (!module->encode(file, options, out.bytes, error))
                throw ImageError(file.path.string() + ": " + error);
        }
        encoded.push_back(std::move(out));
    }
    return encoded;
}

}  // namespace rt
