// The image writer module (raytrace-image.so): the only code that links
// OpenImageIO, for every format but PNG (encode_png.cpp), and the reader of
// the bands `raytrace stitch` assembles. It encodes into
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
    if (ext == ".exr")
        for (const auto& [name, value] : options.exrAttributes) spec.attribute(name, value);
    spec.attribute("oiio:ColorSpace", eightBit ? "sRGB" : "linear");
    return spec;
}

bool encodeImage(const ImageFile& file, const WriteOptions& options, std::vector<uint8_t>& bytes, std::string& error) {
    const std::vector<uint8_t>& srgb8 = file.srgb8;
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

Storage storageOf(OIIO::TypeDesc type) {
    if (type == OIIO::TypeDesc::UINT8) return Storage::Srgb8;
    return type == OIIO::TypeDesc::HALF ? Storage::Half : Storage::Float;
}

bool decodeImage(const std::filesystem::path& path, const std::string& prefix, ImageFile& file,
                 std::vector<std::pair<std::string, std::string>>& attributes, std::string& error) {
    auto in = OIIO::ImageInput::open(path.string());
    if (!in) {
        error = "cannot read: " + OIIO::geterror();
        return false;
    }
    const OIIO::ImageSpec& spec = in->spec();
    file.path = path;
    file.width = uint32_t(spec.width);
    file.height = uint32_t(spec.height);
    file.channels = spec.channelnames;
    file.storage.clear();
    for (int c = 0; c < spec.nchannels; ++c) file.storage.push_back(storageOf(spec.channelformat(c)));
    file.values.resize(size_t(file.width) * file.height * file.channels.size());
    attributes.clear();
    for (const OIIO::ParamValue& p : spec.extra_attribs)
        if (p.type() == OIIO::TypeDesc::STRING && p.name().string().starts_with(prefix))
            attributes.emplace_back(p.name().string(), p.get_string());
    if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, file.values.data())) {
        error = "cannot read: " + in->geterror();
        return false;
    }
    return in->close();
}

const ImageModuleApi kApi{kImageModuleVersion, encodeImage, decodeImage};

}  // namespace
}  // namespace rt

// The entry point has the one type openModule calls (module_file.h): a call through another
// function type is undefined (UBSan: -fsanitize=function).
extern "C" __attribute__((visibility("default"))) const void* raytrace_image_module() {
    return &rt::kApi;
}
