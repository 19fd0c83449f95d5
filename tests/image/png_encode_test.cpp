// The libpng writer against OpenImageIO's PNG writer, which it replaces for
// start-up's sake: the same pixels, options and metadata must give the same
// bytes, or images would change with the writer.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include "encode_png.h"

namespace {

// What OpenImageIO was asked for before the switch (the project's old
// writeTemporary): these attributes, in this order, and zlib level 1.
std::vector<uint8_t> encodeWithOiio(const rt::ImageFile& file, const std::vector<uint8_t>& srgb8,
                                    const rt::WriteOptions& options) {
    OIIO::ImageSpec spec(int(file.width), int(file.height), int(file.channels.size()), OIIO::TypeDesc::UINT8);
    spec.channelnames = file.channels;
    spec.attribute("Software", options.software);
    spec.attribute("ImageDescription", options.description);
    if (!options.dateTime.empty()) spec.attribute("DateTime", options.dateTime);  // OpenImageIO: the tIME chunk
    spec.attribute("png:compressionLevel", 1);
    spec.attribute("oiio:ColorSpace", "sRGB");
    std::vector<unsigned char> bytes;
    OIIO::Filesystem::IOVecOutput memory(bytes);
    auto out = OIIO::ImageOutput::create("x.png");
    EXPECT_TRUE(out && out->set_ioproxy(&memory) && out->open("x.png", spec)) << OIIO::geterror();
    EXPECT_TRUE(out->write_image(OIIO::TypeDesc::UINT8, srgb8.data())) << out->geterror();
    EXPECT_TRUE(out->close()) << out->geterror();
    return bytes;
}

// IEC 61966-2-1 sRGB decoding of an 8-bit level to linear light.
float decodeSrgb8(uint8_t encoded) {
    double v = encoded / 255.0;
    return float(v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4));
}

// Smooth gradients with a little hash noise, so every PNG row filter and
// zlib's matcher get work like a rendered image gives them.
rt::ImageFile testFile(uint32_t width, uint32_t height, const std::vector<std::string>& channels,
                       std::vector<uint8_t>& srgb8) {
    rt::ImageFile file;
    file.path = "y.png";
    file.width = width;
    file.height = height;
    file.channels = channels;
    file.storage.assign(channels.size(), rt::Storage::Srgb8);
    const size_t count = size_t(width) * height * channels.size();
    file.values.resize(count);
    srgb8.resize(count);
    for (size_t i = 0; i < count; ++i) {
        size_t pixel = i / channels.size(), x = pixel % width, y = pixel / width;
        uint32_t hash = uint32_t(i * 2654435761u) >> 29;
        srgb8[i] = uint8_t((x * 255 / width + y * (i % channels.size() + 1) + hash) & 0xFF);
        file.values[i] = decodeSrgb8(srgb8[i]);
    }
    return file;
}

}  // namespace

TEST(PngEncode, SameBytesAsOpenImageIO) {
    rt::WriteOptions options;
    options.software = "raytrace 0.1.0";
    options.description = "raytrace render of scenes/showcase.json, 1920x1080, 1.234 s on llvmpipe";
    const std::vector<std::vector<std::string>> layouts = {{"Y"}, {"R", "G", "B"}};
    for (const auto& channels : layouts) {
        // Without a date, and with one (the tIME chunk) on the RGB images.
        options.dateTime = channels.size() == 3 ? "2000:02:29 23:59:58" : "";
        for (auto [width, height] : {std::pair{64u, 36u}, std::pair{1920u, 1080u}}) {
            std::vector<uint8_t> srgb8;
            rt::ImageFile file = testFile(width, height, channels, srgb8);
            std::vector<uint8_t> ours = rt::encodePng(file, srgb8, options);
            std::vector<uint8_t> theirs = encodeWithOiio(file, srgb8, options);
            EXPECT_EQ(ours.size(), theirs.size()) << channels.size() << " channels, " << width << "x" << height;
            EXPECT_TRUE(ours == theirs) << channels.size() << " channels, " << width << "x" << height;
        }
    }
}

TEST(PngEncode, RefusesWhatPngCannotHold) {
    std::vector<uint8_t> srgb8;
    // Alpha is not written: OpenImageIO would un-premultiply the colour by it.
    for (const std::vector<std::string>& channels : {std::vector<std::string>{"R", "G", "B", "A"}, {"Y", "A"}}) {
        rt::ImageFile file = testFile(4, 4, channels, srgb8);
        EXPECT_THROW(rt::encodePng(file, srgb8, rt::WriteOptions{}), rt::ImageError);
    }
}
