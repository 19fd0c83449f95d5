// The image writer module (raytrace-image.so): the only code that links
// OpenImageIO, for every format but PNG (encode_png.cpp). It encodes into
// memory through an IOProxy and never opens a file, because OpenImageIO's
// JPEG writer (like its PNG writer) does not report a short write (a full
// disk); the caller writes the bytes with checked calls. It links nothing of
// ours, so it keeps its own lowerExtension.
#include <algorithm>
#include <cctype>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include "image_module.h"

namespace rt {
namespace {

OIIO::TypeDesc typeOf(Storage storage) {
    switch (storage) {
    case Storage::Srgb8: return OIIO::TypeDesc::UINT8;
    case Storage::Half: return OIIO::TypeDesc::HALF;
    case Storage::Float: break;
    }
    return OIIO::TypeDesc::FLOAT;
}

std::string lowerExtension(const std::filesystem::path& path) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return ext;
}

OIIO::ImageSpec specFor(const ImageFile& file, bool eightBit, const WriteOptions& options) {
    OIIO::ImageSpec spec(int(file.width), int(file.height), int(file.channels.size()), typeOf(file.storage[0]));
    spec.channelnames = file.channels;
    bool mixed = std::any_of(file.storage.begin(), file.storage.end(),
                             [&](Storage st) { return st != file.storage[0]; });
    if (mixed)
        for (Storage st : file.storage) spec.channelformats.push_back(typeOf(st));
    if (!options.software.empty()) spec.attribute("Software", options.software);
    if (!options.description.empty()) spec.attribute("ImageDescription", options.description);
    if (!options.dateTime.empty()) spec.attribute("DateTime", options.dateTime);
    std::string ext = lowerExtension(file.path);
    if (ext == ".jpg" || ext == ".jpeg") spec.attribute("CompressionQuality", options.jpegQuality);
    // Through an IOProxy, OpenImageIO 2.4 points a TIFF's first directory at
    // its EXIF sub-directory, leaving a file no reader opens ("missing
    // required ImageLength"); without the EXIF block (whose only entry would
    // be ColorSpace = 1, sRGB) the file is whole.
    if (ext == ".tif" || ext == ".tiff") spec.attribute("tiff:write_exif", 0);
    spec.attribute("oiio:ColorSpace", eightBit ? "sRGB" : "linear");
    return spec;
}

bool encodeImage(const ImageFile& file, const std::vector<uint8_t>& srgb8, const WriteOptions& options,
                 std::vector<uint8_t>& bytes, std::string& error) {
    const std::string name = file.path.string();  // picks the format by its extension
    auto out = OIIO::ImageOutput::create(name);
    if (!out) {
        error = "cannot create an image writer: " + OIIO::geterror();
        return false;
    }
    bytes.clear();
    OIIO::Filesystem::IOVecOutput memory(bytes);
    if (!out->set_ioproxy(&memory) || !out->open(name, specFor(file, !srgb8.empty(), options))) {
        error = "cannot encode: " + out->geterror();
        return false;
    }
    bool written = srgb8.empty() ? out->write_image(OIIO::TypeDesc::FLOAT, file.values.data())
                                 : out->write_image(OIIO::TypeDesc::UINT8, srgb8.data());
    bool closed = out->close();
    if (!written || !closed) {
        error = "cannot encode: " + out->geterror();
        return false;
    }
    return true;
}

const ImageModuleApi kApi{kImageModuleVersion, encodeImage};

}  // namespace
}  // namespace rt

// The entry point has the one type openModule calls (module_file.h): a call through another
// function type is undefined (UBSan: -fsanitize=function).
extern "C" __attribute__((visibility("default"))) const void* raytrace_image_module() {
    return &rt::kApi;
}
