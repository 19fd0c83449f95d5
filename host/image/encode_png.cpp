#include "encode_png.h"

#include <csetjmp>
#include <cstdio>
#include <string>

#include <png.h>
#include <zlib.h>

#include "file_extension.h"

namespace rt {
namespace {

struct PngWrite {
    const ImageFile* file;
    const uint8_t* pixels;
    const WriteOptions* options;
    std::vector<uint8_t>* bytes;
    char error[256];
};

void appendBytes(png_structp png, png_bytep data, png_size_t size) {
    auto* bytes = static_cast<std::vector<uint8_t>*>(png_get_io_ptr(png));
    bytes->insert(bytes->end(), data, data + size);
}

void flushNothing(png_structp) {}

void onPngError(png_structp png, png_const_charp message) {
    auto* w = static_cast<PngWrite*>(png_get_error_ptr(png));
    std::snprintf(w->error, sizeof w->error, "%s", message);
    png_longjmp(png, 1);
}

void onPngWarning(png_structp, png_const_charp) {}

// libpng reports errors by longjmp, so this frame holds nothing with a
// destructor. Returns false with w.error set on failure.
bool writePng(PngWrite& w) {
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &w, onPngError, onPngWarning);
    if (!png) {
        std::snprintf(w.error, sizeof w.error, "out of memory");
        return false;
    }
    png_infop info = png_create_info_struct(png);
    if (!info || setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        return false;
    }
    const ImageFile& f = *w.file;
    const size_t channels = f.channels.size();
    png_set_write_fn(png, w.bytes, appendBytes, flushNothing);
    // What OpenImageIO 2.4 sets (pngoutput.cpp, png_pvt.h write_info), but
    // compressed for speed: zlib level 1 (the default, 6, spends most of a
    // 1080p write compressing), and every row Paeth-filtered and run-length
    // coded (Z_RLE) instead of libpng trying all five filters on each row. On
    // five 1080p renders that halved the encode again (0.070-0.122 s to
    // 0.034-0.062 s) and made four of the files 16-47 % smaller, one 3 % larger
    // (docs/bench/attempts.md, "Writing the image"). Then the sRGB chunk trio, a zero
    // oFFs and one tEXt per attribute in the order they were added to its ImageSpec.
    png_set_compression_level(png, 1);
    png_set_compression_strategy(png, Z_RLE);
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_PAETH);
    png_set_IHDR(png, info, f.width, f.height, 8, channels == 1 ? PNG_COLOR_TYPE_GRAY : PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_set_sRGB_gAMA_and_cHRM(png, info, PNG_sRGB_INTENT_ABSOLUTE);
    png_set_oFFs(png, info, 0, 0, PNG_OFFSET_PIXEL);
    // DateTime as OpenImageIO maps it: the tIME chunk, which libpng places itself.
    png_time modified{};
    if (std::sscanf(w.options->dateTime.c_str(), "%4hu:%2hhu:%2hhu %2hhu:%2hhu:%2hhu", &modified.year, &modified.month,
                    &modified.day, &modified.hour, &modified.minute, &modified.second) == 6)
        png_set_tIME(png, info, &modified);
    png_text text[3] = {};
    int count = 0;
    auto addText = [&](const char* key, const std::string& value) {
        text[count].compression = PNG_TEXT_COMPRESSION_NONE;
        text[count].key = const_cast<char*>(key);
        text[count].text = const_cast<char*>(value.c_str());
        ++count;
    };
    static const std::string colorSpace = "sRGB";
    if (!w.options->software.empty()) addText("Software", w.options->software);
    if (!w.options->description.empty()) addText("Description", w.options->description);
    addText("oiio:ColorSpace", colorSpace);
    png_set_text(png, info, text, count);
    png_write_info(png, info);
    const size_t rowBytes = size_t(f.width) * channels;
    for (uint32_t y = 0; y < f.height; ++y) png_write_row(png, w.pixels + y * rowBytes);
    png_write_end(png, info);
    png_destroy_write_struct(&png, &info);
    return true;
}

}  // namespace

bool isPng(const std::filesystem::path& path) { return lowerExtension(path) == ".png"; }

std::vector<uint8_t> encodePng(const ImageFile& file, const WriteOptions& options) {
    const std::vector<uint8_t>& srgb8 = file.srgb8;
    if ((file.channels.size() != 1 && file.channels.size() != 3) ||
        srgb8.size() != size_t(file.width) * file.height * file.channels.size())
        throw ImageError(file.path.string() + ": this PNG writer takes 1 or 3 8-bit channels");
    std::vector<uint8_t> bytes;
    bytes.reserve(srgb8.size() / 4 + 4096);  // most renders compress below a quarter: few regrowths
    PngWrite w{&file, srgb8.data(), &options, &bytes, {}};
    if (!writePng(w)) throw ImageError(file.path.string() + ": cannot encode: " + w.error);
    return bytes;
}

}  // namespace rt
