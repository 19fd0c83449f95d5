#include "image.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <cmath>
#include <system_error>

#include <unistd.h>

#include "atomic_write.h"
#include "encode_png.h"
#include "image_module.h"

namespace rt {
std::string lowerExtension(const std::filesystem::path& path) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return ext;
}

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
// on the linear segment, so the loop runs at most once or twice; a binary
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

}  // namespace

uint8_t encodeSrgb8Fast(float linear) {
    static const SrgbTable table;
    if (!(linear > 0.0f)) return 0;  // also NaN
    if (linear >= 1.0f) return 255;
    uint32_t level = table.bucketLevel[std::bit_cast<uint32_t>(linear) >> SrgbTable::kBucketShift];
    while (linear >= table.thresholds[level]) ++level;
    return uint8_t(level);
}

bool isSupportedOutputExtension(const std::filesystem::path& path) {
    static const char* known[] = {".png", ".jpg", ".jpeg", ".tif", ".tiff", ".ppm", ".exr", ".hdr"};
    std::string ext = lowerExtension(path);
    return std::any_of(std::begin(known), std::end(known), [&](const char* k) { return ext == k; });
}

bool isFloatFormat(const std::filesystem::path& path) {
    std::string ext = lowerExtension(path);
    return ext == ".exr" || ext == ".hdr";
}

void checkWritablePath(const std::filesystem::path& path) {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (path.empty()) throw InputError("no output path given");
    const std::string name = path.string();
    if (fs::is_directory(path, ec)) throw InputError(name + ": is a directory, expected a file name");
    fs::path dir = path.parent_path().empty() ? fs::path(".") : path.parent_path();
    if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
        throw InputError(name + ": directory " + dir.string() + " is a file, not a directory");
    if (!fs::is_directory(dir, ec)) throw InputError(name + ": directory " + dir.string() + " does not exist");
    if (::access(dir.c_str(), W_OK) != 0) throw InputError(name + ": directory " + dir.string() + " is not writable");
    if (fs::exists(path, ec) && ::access(path.c_str(), W_OK) != 0)
        throw InputError(name + ": existing file is not writable");
    const long nameMax = ::pathconf(dir.c_str(), _PC_NAME_MAX);
    const std::size_t nameBytes = path.filename().string().size();
    if (nameMax > 0 && nameBytes > std::size_t(nameMax))
        throw InputError(name + ": file name of " + std::to_string(nameBytes) + " bytes is longer than the " +
                         std::to_string(nameMax) + " its folder allows");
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
    Storage storage = !isFloatFormat(path)                                 ? Storage::Srgb8
                      : options.exrHalf && lowerExtension(path) == ".exr" ? Storage::Half
                                                                           : Storage::Float;
    appendChannels(file, image, {"R", "G", "B"}, {0, 1, 2}, storage);
    return file;
}

void appendChannels(ImageFile& file, const Image& source, const std::vector<std::string>& names,
                    const std::vector<int>& components, Storage storage) {
    const size_t pixels = size_t(file.width) * file.height;
    const size_t oldCount = file.channels.size(), newCount = oldCount + names.size();
    std::vector<float> values(pixels * newCount);
    for (size_t i = 0; i < pixels; ++i) {
        for (size_t c = 0; c < oldCount; ++c) values[i * newCount + c] = file.values[i * oldCount + c];
        for (size_t c = 0; c < names.size(); ++c)
            values[i * newCount + oldCount + c] = source.rgba[i * 4 + size_t(components[c])];
    }
    file.values = std::move(values);
    file.channels.insert(file.channels.end(), names.begin(), names.end());
    file.storage.insert(file.storage.end(), names.size(), storage);
}

void writeImageFiles(const std::vector<ImageFile>& files, const WriteOptions& options, const ImageModule* module) {
    std::vector<FileBytes> encoded;
    for (const ImageFile& file : files) {
        if (!isSupportedOutputExtension(file.path)) throw ImageError(file.path.string() + ": unsupported output extension");
        std::vector<uint8_t> srgb8;
        if (!isFloatFormat(file.path)) {
            srgb8.resize(file.values.size());
            std::transform(file.values.begin(), file.values.end(), srgb8.begin(), encodeSrgb8Fast);
        }
        FileBytes out{file.path, {}};
        if (isPng(file.path)) {
            out.bytes = encodePng(file, srgb8, options);
        } else {
            if (!module) throw ImageError(file.path.string() + ": the image writer module was not loaded");
            std::string error;
            if (!module->encode(file, srgb8, options, out.bytes, error))
                throw ImageError(file.path.string() + ": " + error);
        }
        encoded.push_back(std::move(out));
    }
    writeFilesAtomically(encoded);
}

}  // namespace rt
