#include "encode_png.h"

#include <algorithm>
#include <array>
#include <csetjmp>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <png.h>
#include <zlib.h>

#include "file_extension.h"
#include "worker_threads.h"

namespace rt {
namespace {

struct PngWrite {
    const ImageFile* file;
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
    // What OpenImageIO 2.4 sets (pngoutput.cpp, png_pvt.h write_info): the
    // sRGB chunk trio, a zero oFFs and one tEXt per attribute in the order
    // they were added to its ImageSpec. libpng writes those chunks, up to the
    // pixel data; the IDAT chunks are written below (writeIdat).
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
    // Every chunk before the pixels: png_write_end would write only IEND after
    // them, the text and tIME being written here already.
    png_write_info(png, info);
    png_destroy_write_struct(&png, &info);
    return true;
}

void appendBigEndian(std::vector<uint8_t>& out, uint32_t value) {
    const uint8_t bytes[4] = {uint8_t(value >> 24), uint8_t(value >> 16), uint8_t(value >> 8), uint8_t(value)};
    out.insert(out.end(), bytes, bytes + 4);
}

// One chunk: length, type, data, and the CRC of type and data.
void appendChunk(std::vector<uint8_t>& out, const char (&type)[5], const uint8_t* data, size_t size) {
    appendBigEndian(out, uint32_t(size));
    out.insert(out.end(), type, type + 4);
    if (size) out.insert(out.end(), data, data + size);
    uLong crc = crc32(0, reinterpret_cast<const Bytef*>(type), 4);
    if (size) crc = crc32_z(crc, data, size);
    appendBigEndian(out, uint32_t(crc));
}

// One row with its filter byte in front: Paeth (PNG 1.2, section 6.6)
// against the row above. With no row above (b = c = 0) the predictor is the
// byte to the left; in the first pixel (a = c = 0) the byte above.
void paethRow(const uint8_t* row, const uint8_t* up, size_t rowBytes, size_t bpp, uint8_t* out) {
    *out++ = 4;
    const size_t first = std::min(bpp, rowBytes);
    for (size_t x = 0; x < first; ++x) out[x] = uint8_t(row[x] - (up ? up[x] : 0));
    if (!up) {
        for (size_t x = first; x < rowBytes; ++x) out[x] = uint8_t(row[x] - row[x - bpp]);
        return;
    }
    for (size_t x = first; x < rowBytes; ++x) {
        const int a = row[x - bpp], b = up[x], c = up[x - bpp];
        const int pa = std::abs(b - c), pb = std::abs(a - c), pc = std::abs(a + b - 2 * c);
        out[x] = uint8_t(row[x] - (pa <= pb && pa <= pc ? a : pb <= pc ? b : c));
    }
}

// zlib's deflate state, ended however its owner leaves.
struct Deflater {
    z_stream z{};
    bool open = false;
    Deflater() { open = deflateInit2(&z, 1, Z_DEFLATED, -15, 8, Z_RLE) == Z_OK; }
    ~Deflater() {
        if (open) deflateEnd(&z);
    }
    Deflater(const Deflater&) = delete;
    Deflater& operator=(const Deflater&) = delete;
};

// Rows [y0, y1), filtered, as raw deflate data (zlib level 1, run-length
// coded) appended to out, ending on a byte boundary (Z_SYNC_FLUSH) unless they
// end the image (Z_FINISH): parts compressed alone concatenate into one
// stream. Row by row, so that no copy of the image is made. Sets adler to the
// Adler-32 of the filtered rows.
bool deflateRows(const uint8_t* pixels, size_t rowBytes, size_t bpp, uint32_t y0, uint32_t y1, bool last,
                 std::vector<uint8_t>& out, uLong& adler) {
    Deflater deflater;  // raw deflate (no zlib header: writeIdat writes one for all parts), level 1, Z_RLE
    if (!deflater.open) return false;
    z_stream& z = deflater.z;
    std::vector<uint8_t> filtered(rowBytes + 1);
    std::array<uint8_t, 1 << 16> chunk;
    adler = adler32(0, nullptr, 0);
    bool ok = true;
    for (uint32_t y = y0; y < y1 && ok; ++y) {
        const uint8_t* row = pixels + size_t(y) * rowBytes;
        paethRow(row, y > 0 ? row - rowBytes : nullptr, rowBytes, bpp, filtered.data());
        adler = adler32_z(adler, filtered.data(), filtered.size());
        z.next_in = filtered.data();
        z.avail_in = uInt(filtered.size());
        const int flush = y + 1 < y1 ? Z_NO_FLUSH : last ? Z_FINISH : Z_SYNC_FLUSH;
        int status;
        do {  // until the row is taken and, at the end, everything is out
            z.next_out = chunk.data();
            z.avail_out = uInt(chunk.size());
            status = deflate(&z, flush);
            out.insert(out.end(), chunk.data(), chunk.data() + (chunk.size() - z.avail_out));
        } while (status == Z_OK && (z.avail_in > 0 || z.avail_out == 0 || flush == Z_FINISH));
        ok = flush == Z_FINISH ? status == Z_STREAM_END : status == Z_OK || status == Z_BUF_ERROR;
    }
    return ok;
}

// The pixels as IDAT chunks, one zlib stream cut into one part per core: each
// part filtered and compressed on its own thread into a chunk of its own
// (parts below 1 MB of rows stay together). A 1080p render's encode on 2
// cores: docs/bench/attempts.md, "Writing the image".
bool writeIdat(const ImageFile& f, const uint8_t* pixels, std::vector<uint8_t>& bytes) {
    constexpr size_t kMinPartBytes = size_t(1) << 20;
    constexpr size_t kMaxChunk = size_t(1) << 30;  // a chunk's length may not pass 2^31 - 1
    const size_t bpp = f.channels.size(), rowBytes = size_t(f.width) * bpp;
    const size_t parts = std::clamp<size_t>(size_t(f.height) * rowBytes / kMinPartBytes, 1,
                                            std::min<size_t>(workerThreads(0), f.height));
    std::vector<std::vector<uint8_t>> data(parts);
    std::vector<uLong> adler(parts);
    std::vector<char> ok(parts, 0);
    auto firstRow = [&](size_t k) { return uint32_t(f.height * k / parts); };  // of part k; part parts ends the image
    forEachRange(parts, [&](size_t k) {
        const uint32_t y0 = firstRow(k), y1 = firstRow(k + 1);
        try {
            data[k].reserve((y1 - y0) * rowBytes / 4 + 4096);
            ok[k] = deflateRows(pixels, rowBytes, bpp, y0, y1, k + 1 == parts, data[k], adler[k]);
        } catch (const std::bad_alloc&) {
            ok[k] = 0;
        }
    });
    if (std::count(ok.begin(), ok.end(), 0) != 0) return false;
    // The zlib header (RFC 1950: deflate, 32 K window, the level flag zlib
    // writes for level 1) before the first part, the Adler-32 of the whole
    // filtered image after the last.
    data.front().insert(data.front().begin(), {0x78, 0x01});
    uLong whole = adler[0];
    for (size_t k = 1; k < parts; ++k)
        whole = adler32_combine(whole, adler[k], z_off_t(size_t(firstRow(k + 1) - firstRow(k)) * (rowBytes + 1)));
    appendBigEndian(data.back(), uint32_t(whole));
    for (const std::vector<uint8_t>& part : data)
        for (size_t at = 0; at < part.size(); at += kMaxChunk)
            appendChunk(bytes, "IDAT", part.data() + at, std::min(kMaxChunk, part.size() - at));
    appendChunk(bytes, "IEND", nullptr, 0);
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
    PngWrite w{&file, &options, &bytes, {}};
    if (!writePng(w)) throw ImageError(file.path.string() + ": cannot encode: " + w.error);
    if (!writeIdat(file, srgb8.data(), bytes)) throw ImageError(file.path.string() + ": cannot encode: out of memory");
    return bytes;
}

}  // namespace rt
