// The libpng writer against OpenImageIO's PNG writer, which it replaces for
// start-up's sake: the same pixels, options and metadata must give the same
// chunks (header, colour space, offsets, time, text, in order), and
// OpenImageIO must read back the very levels written. Only the compressed
// pixel stream differs: ours filters every row with Paeth and run-length
// codes it (encode_png.cpp), which OpenImageIO cannot be asked for.
#include <gtest/gtest.h>

#include <algorithm>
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
std::vector<uint8_t> encodeWithOiio(const rt::ImageFile& file, const rt::WriteOptions& options) {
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
    EXPECT_TRUE(out->write_image(OIIO::TypeDesc::UINT8, file.srgb8.data())) << out->geterror();
    EXPECT_TRUE(out->close()) << out->geterror();
    return bytes;
}

// Smooth gradients with a little hash noise, so every PNG row filter and
// zlib's matcher get work like a rendered image gives them.
rt::ImageFile testFile(uint32_t width, uint32_t height, const std::vector<std::string>& channels) {
    rt::ImageFile file;
    file.path = "y.png";
    file.width = width;
    file.height = height;
    file.channels = channels;
    file.storage.assign(channels.size(), rt::Storage::Srgb8);
    const size_t count = size_t(width) * height * channels.size();
    std::vector<uint8_t>& srgb8 = file.srgb8;
    srgb8.resize(count);
    for (size_t i = 0; i < count; ++i) {
        size_t pixel = i / channels.size(), x = pixel % width, y = pixel / width;
        uint32_t hash = uint32_t(i * 2654435761u) >> 29;
        srgb8[i] = uint8_t((x * 255 / width + y * (i % channels.size() + 1) + hash) & 0xFF);
    }
    return file;
}

struct Chunk {
    std::string type;
    std::vector<uint8_t> bytes;  // length, type, data and CRC as in the file
    bool operator==(const Chunk&) const = default;
};

// The chunks of a PNG file (ISO/IEC 15948 §5.3), after its 8-byte signature;
// a truncated chunk fails the test.
std::vector<Chunk> pngChunks(const std::vector<uint8_t>& png) {
    static const uint8_t signature[8] = {137, 80, 78, 71, 13, 10, 26, 10};
    std::vector<Chunk> chunks;
    EXPECT_TRUE(png.size() >= 8 && std::equal(signature, signature + 8, png.begin()));
    for (size_t at = 8; at + 12 <= png.size();) {
        const size_t length = size_t(png[at]) << 24 | size_t(png[at + 1]) << 16 | size_t(png[at + 2]) << 8 | png[at + 3];
        const size_t end = at + 12 + length;
        if (end > png.size()) {
            ADD_FAILURE() << "chunk at byte " << at << " runs past the end";
            break;
        }
        chunks.push_back({std::string(png.begin() + ptrdiff_t(at + 4), png.begin() + ptrdiff_t(at + 8)),
                          std::vector<uint8_t>(png.begin() + ptrdiff_t(at), png.begin() + ptrdiff_t(end))});
        at = end;
    }
    return chunks;
}

std::vector<Chunk> withoutPixelData(const std::vector<Chunk>& chunks) {
    std::vector<Chunk> kept;
    for (const Chunk& c : chunks)
        if (c.type != "IDAT") kept.push_back(c);
    return kept;
}

// The 8-bit levels OpenImageIO decodes from PNG bytes.
std::vector<uint8_t> decodeWithOiio(const std::vector<uint8_t>& png, const rt::ImageFile& file) {
    OIIO::Filesystem::IOMemReader memory(png.data(), png.size());
    auto in = OIIO::ImageInput::open("x.png", nullptr, &memory);
    std::vector<uint8_t> levels;
    if (!in) {
        ADD_FAILURE() << OIIO::geterror();
        return levels;
    }
    EXPECT_EQ(in->spec().width, int(file.width));
    EXPECT_EQ(in->spec().height, int(file.height));
    EXPECT_EQ(in->spec().nchannels, int(file.channels.size()));
    levels.resize(size_t(file.width) * file.height * file.channels.size());
    EXPECT_TRUE(in->read_image(0, 0, 0, int(file.channels.size()), OIIO::TypeDesc::UINT8, levels.data()))
        << in->geterror();
    return levels;
}

}  // namespace

TEST(PngEncode, SameChunksAndLevelsAsOpenImageIO) {
    rt::WriteOptions options;
    options.software = "raytrace 0.1.0";
    options.description = "raytrace render of scenes/showcase.json, 1920x1080, 1.234 s on llvmpipe";
    const std::vector<std::vector<std::string>> layouts = {{"Y"}, {"R", "G", "B"}};
    for (const auto& channels : layouts) {
        // Without a date, and with one (the tIME chunk) on the RGB images.
        options.dateTime = channels.size() == 3 ? "2000:02:29 23:59:58" : "";
        for (auto [width, height] : {std::pair{64u, 36u}, std::pair{1920u, 1080u}}) {
            const rt::ImageFile file = testFile(width, height, channels);
            std::vector<uint8_t> ours = rt::encodePng(file, options);
            std::vector<uint8_t> theirs = encodeWithOiio(file, options);
            const std::vector<Chunk> ourChunks = pngChunks(ours), theirChunks = pngChunks(theirs);
            ASSERT_FALSE(ourChunks.empty());
            EXPECT_TRUE(withoutPixelData(ourChunks) == withoutPixelData(theirChunks))
                << channels.size() << " channels, " << width << "x" << height;
            EXPECT_EQ(ourChunks.back().type, "IEND");
            EXPECT_TRUE(decodeWithOiio(ours, file) == file.srgb8) << channels.size() << " channels, " << width << "x" << height;
        }
    }
}

TEST(PngEncode, RefusesWhatPngCannotHold) {
    // Alpha is not written: OpenImageIO would un-premultiply the colour by it.
    for (const std::vector<std::string>& channels : {std::vector<std::string>{"R", "G", "B", "A"}, {"Y", "A"}}) {
        rt::ImageFile file = testFile(4, 4, channels);
        EXPECT_THROW(rt::encodePng(file, rt::WriteOptions{}), rt::ImageError);
    }
}
