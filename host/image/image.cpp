#include "image.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstring>
#include <system_error>

#include <fcntl.h>
#include <unistd.h>

#include <OpenImageIO/imageio.h>

#include "temp_files.h"

namespace rt {
namespace {

std::string lowerExtension(const std::filesystem::path& path) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return ext;
}

// fsync so that a crash after the rename cannot leave a name pointing at
// unwritten blocks.
void syncFile(const std::filesystem::path& path) {
    int fd = ::open(path.c_str(), O_RDONLY);
    if (fd < 0) return;
    ::fsync(fd);
    ::close(fd);
}

}  // namespace

uint8_t encodeSrgb8(float linear) {
    if (!(linear > 0.0f)) return 0;  // also NaN
    if (linear >= 1.0f) return 255;
    double x = linear;
    double encoded = x < 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1.0 / 2.4) - 0.055;
    return uint8_t(std::lround(encoded * 255.0));
}

namespace {

// thresholds[k] is the smallest float that encodeSrgb8 maps above level k,
// found by bisection over float bit patterns (the map is monotonic), so the
// table lookup gives encodeSrgb8's result for every float without a pow.
struct SrgbThresholds {
    std::array<float, 255> thresholds;
    SrgbThresholds() {
        for (int k = 0; k < 255; ++k) {
            uint32_t lo = 0, hi = 0x3F800000u;  // bits of 0.0f and 1.0f
            while (lo < hi) {
                uint32_t mid = lo + (hi - lo) / 2;
                float x;
                std::memcpy(&x, &mid, sizeof x);
                if (encodeSrgb8(x) > k) hi = mid;
                else lo = mid + 1;
            }
            std::memcpy(&thresholds[k], &lo, sizeof(float));
        }
    }
};

}  // namespace

uint8_t encodeSrgb8Fast(float linear) {
    static const SrgbThresholds table;
    if (!(linear > 0.0f)) return 0;
    return uint8_t(std::upper_bound(table.thresholds.begin(), table.thresholds.end(), linear) -
                   table.thresholds.begin());
}

float decodeSrgb8(uint8_t encoded) {
    double v = encoded / 255.0;
    return float(v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4));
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

std::optional<std::string> checkOutputPath(const std::filesystem::path& path) {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (path.empty()) return "no output path given";
    if (fs::is_directory(path, ec)) return path.string() + ": is a directory, expected an image file name";
    if (!isSupportedOutputExtension(path))
        return path.string() + ": unsupported output extension \"" + path.extension().string() +
               "\"; use .png, .jpg, .tif, .ppm, .exr or .hdr";
    fs::path dir = path.parent_path().empty() ? fs::path(".") : path.parent_path();
    if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
        return path.string() + ": directory " + dir.string() + " is a file, not a directory";
    if (!fs::is_directory(dir, ec)) return path.string() + ": directory " + dir.string() + " does not exist";
    if (::access(dir.c_str(), W_OK) != 0) return path.string() + ": directory " + dir.string() + " is not writable";
    if (fs::exists(path, ec) && ::access(path.c_str(), W_OK) != 0)
        return path.string() + ": existing file is not writable";
    return std::nullopt;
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

namespace {

OIIO::TypeDesc typeOf(Storage storage) {
    switch (storage) {
    case Storage::Srgb8: return OIIO::TypeDesc::UINT8;
    case Storage::Half: return OIIO::TypeDesc::HALF;
    case Storage::Float: break;
    }
    return OIIO::TypeDesc::FLOAT;
}

std::filesystem::path temporaryPath(const std::filesystem::path& path) {
    std::filesystem::path dir = path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path();
    // Appends rather than operator+ chains, which trip GCC 12's false -Wrestrict (GCC bug 105329).
    std::string name = ".";
    name += path.stem().string();
    name += ".tmp";
    name += std::to_string(::getpid());
    name += lowerExtension(path);
    return dir / name;
}

// Writes `file` to `temp` and syncs it; returns an error message, empty on success.
std::string writeTemporary(const ImageFile& file, const std::filesystem::path& temp, const WriteOptions& options) {
    const bool eightBit = !isFloatFormat(file.path);
    const int channels = int(file.channels.size());
    OIIO::ImageSpec spec(int(file.width), int(file.height), channels, typeOf(file.storage[0]));
    spec.channelnames = file.channels;
    bool mixed = std::any_of(file.storage.begin(), file.storage.end(),
                             [&](Storage st) { return st != file.storage[0]; });
    if (mixed)
        for (Storage st : file.storage) spec.channelformats.push_back(typeOf(st));
    if (!options.software.empty()) spec.attribute("Software", options.software);
    if (!options.description.empty()) spec.attribute("ImageDescription", options.description);
    std::string ext = lowerExtension(file.path);
    if (ext == ".jpg" || ext == ".jpeg") spec.attribute("CompressionQuality", options.jpegQuality);
    // zlib level 6 (the default) spends most of a 1080p write compressing; level 1
    // is several times faster for files a few percent larger.
    if (ext == ".png") spec.attribute("png:compressionLevel", 1);
    spec.attribute("oiio:ColorSpace", eightBit ? "sRGB" : "linear");

    std::vector<uint8_t> encoded;
    const void* data = file.values.data();
    OIIO::TypeDesc dataType = OIIO::TypeDesc::FLOAT;
    if (eightBit) {
        encoded.resize(file.values.size());
        std::transform(file.values.begin(), file.values.end(), encoded.begin(), encodeSrgb8Fast);
        data = encoded.data();
        dataType = OIIO::TypeDesc::UINT8;
    }
    auto out = OIIO::ImageOutput::create(temp.string());
    if (!out) return "cannot create an image writer: " + OIIO::geterror();
    if (!out->open(temp.string(), spec)) return "cannot open for writing: " + out->geterror();
    if (!out->write_image(dataType, data)) {
        std::string err = out->geterror();
        out->close();
        return "write failed: " + err;
    }
    if (!out->close()) return "write failed while closing: " + out->geterror();
    syncFile(temp);
    return {};
}

}  // namespace

void writeImageFiles(const std::vector<ImageFile>& files, const WriteOptions& options) {
    namespace fs = std::filesystem;
    std::vector<fs::path> temps;
    std::vector<TempFileRegistration> registered;  // what a second Ctrl-C unlinks (temp_files.h)
    auto fail = [&](const fs::path& path, const std::string& why) {
        std::error_code ec;
        for (const fs::path& t : temps) fs::remove(t, ec);
        throw ImageError(path.string() + ": " + why);
    };
    for (const ImageFile& file : files) {
        if (!isSupportedOutputExtension(file.path)) fail(file.path, "unsupported output extension");
        temps.push_back(temporaryPath(file.path));
        registered.emplace_back(temps.back().c_str());
        std::string error = writeTemporary(file, temps.back(), options);
        if (!error.empty()) fail(file.path, error);
    }
    for (size_t i = 0; i < files.size(); ++i) {
        std::error_code ec;
        fs::rename(temps[i], files[i].path, ec);
        if (ec) {
            temps.erase(temps.begin(), temps.begin() + std::ptrdiff_t(i));
            fail(files[i].path, "cannot move the finished image into place: " + ec.message());
        }
    }
}

void writeImage(const std::filesystem::path& path, const Image& image, const WriteOptions& options) {
    writeImageFiles({colorFile(path, image, options)}, options);
}

}  // namespace rt
