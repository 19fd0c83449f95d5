#include "image.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <system_error>

#include <fcntl.h>
#include <unistd.h>

#include <OpenImageIO/imageio.h>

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
    if (!fs::is_directory(dir, ec)) return path.string() + ": directory " + dir.string() + " does not exist";
    if (::access(dir.c_str(), W_OK) != 0) return path.string() + ": directory " + dir.string() + " is not writable";
    if (fs::exists(path, ec) && ::access(path.c_str(), W_OK) != 0)
        return path.string() + ": existing file is not writable";
    return std::nullopt;
}

void writeImage(const std::filesystem::path& path, const Image& image, const WriteOptions& options) {
    namespace fs = std::filesystem;
    if (!isSupportedOutputExtension(path))
        throw ImageError(path.string() + ": unsupported output extension");
    const bool floatOut = isFloatFormat(path);
    const std::string ext = lowerExtension(path);
    const int channels = 3;

    OIIO::TypeDesc type = floatOut ? (options.exrHalf && ext == ".exr" ? OIIO::TypeDesc::HALF
                                                                       : OIIO::TypeDesc::FLOAT)
                                   : OIIO::TypeDesc::UINT8;
    OIIO::ImageSpec spec(int(image.width), int(image.height), channels, type);
    if (!options.software.empty()) spec.attribute("Software", options.software);
    if (!options.description.empty()) spec.attribute("ImageDescription", options.description);
    if (ext == ".jpg" || ext == ".jpeg") spec.attribute("CompressionQuality", options.jpegQuality);
    if (!floatOut) spec.attribute("oiio:ColorSpace", "sRGB");
    else spec.attribute("oiio:ColorSpace", "linear");

    const size_t pixels = size_t(image.width) * image.height;
    std::vector<float> rgbFloat;
    std::vector<uint8_t> rgb8;
    const void* data = nullptr;
    if (floatOut) {
        rgbFloat.resize(pixels * channels);
        for (size_t i = 0; i < pixels; ++i)
            for (int c = 0; c < channels; ++c) rgbFloat[i * channels + c] = image.rgba[i * 4 + c];
        data = rgbFloat.data();
    } else {
        rgb8.resize(pixels * channels);
        for (size_t i = 0; i < pixels; ++i)
            for (int c = 0; c < channels; ++c) rgb8[i * channels + c] = encodeSrgb8(image.rgba[i * 4 + c]);
        data = rgb8.data();
    }

    fs::path dir = path.parent_path().empty() ? fs::path(".") : path.parent_path();
    fs::path temp = dir / ("." + path.stem().string() + ".tmp" + std::to_string(::getpid()) + ext);
    auto fail = [&](const std::string& why) {
        std::error_code ec;
        fs::remove(temp, ec);
        throw ImageError(path.string() + ": " + why);
    };
    auto out = OIIO::ImageOutput::create(temp.string());
    if (!out) fail("cannot create an image writer: " + OIIO::geterror());
    if (!out->open(temp.string(), spec)) fail("cannot open for writing: " + out->geterror());
    OIIO::TypeDesc dataType = floatOut ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8;
    if (!out->write_image(dataType, data)) {
        std::string err = out->geterror();
        out->close();
        fail("write failed: " + err);
    }
    if (!out->close()) fail("write failed while closing: " + out->geterror());
    syncFile(temp);
    std::error_code ec;
    fs::rename(temp, path, ec);
    if (ec) fail("cannot move the finished image into place: " + ec.message());
}

}  // namespace rt
