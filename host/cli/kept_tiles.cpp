#include "kept_tiles.h"

#include <cstring>
#include <fstream>
#include <sstream>

#include "atomic_write.h"
#include "band_identity.h"
#include "error.h"

namespace rt {
namespace {

constexpr const char* kMagic = "raytrace kept tiles 1";

std::string aovText(const AovSelection& s) {
    std::string text;
    for (const std::string& name : aovNames())
        if ((name == "depth" && s.depth) || (name == "normal" && s.normal) || (name == "albedo" && s.albedo))
            text += (text.empty() ? "" : ",") + name;
    return text.empty() ? "none" : text;
}

std::vector<const Image*> pixelBlocks(const KeptTiles& kept) {
    std::vector<const Image*> blocks = {&kept.color};
    if (kept.identity.aovs.any()) {
        blocks.push_back(&kept.aovImages.normalDepth);
        blocks.push_back(&kept.aovImages.albedo);
    }
    return blocks;
}

// The top `rows` rows of an image.
Image topRows(const Image& image, uint32_t rows) {
    Image top;
    top.width = image.width;
    top.height = rows;
    top.rgba.assign(image.rgba.begin(), image.rgba.begin() + std::ptrdiff_t(size_t(image.width) * rows * 4));
    return top;
}

// `top` with `bottom`'s rows below it (both of one width).
Image stacked(const Image& top, const Image& bottom) {
    if (top.width != bottom.width) throw BugError("stacking images of different widths");
    Image out = top;
    out.height = top.height + bottom.height;
    out.rgba.insert(out.rgba.end(), bottom.rgba.begin(), bottom.rgba.end());
    return out;
}

}  // namespace

std::filesystem::path keptTilesPath(const std::filesystem::path& output) {
    // In the output's folder as the command line names it: "out.png" -> ".out.png.partial".
    return output.parent_path() / hiddenSibling(output, output.extension().string() + ".partial").filename();
}

std::vector<uint8_t> keptTilesBytes(const KeptTiles& kept) {
    const KeptIdentity& id = kept.identity;
    const PixelRect& w = id.window;
    std::ostringstream header;
    header << kMagic << "\nfingerprint " << id.fingerprint << "\nimage " << id.fullWidth << " " << id.fullHeight
           << "\nwindow " << w.x0 << " " << w.y0 << " " << w.x1 << " " << w.y1 << "\naovs " << aovText(id.aovs)
           << "\nrows " << kept.rows << "\n\n";
    const std::string text = header.str();
    std::vector<uint8_t> bytes(text.begin(), text.end());
    const size_t blockBytes = size_t(w.width()) * kept.rows * 4 * sizeof(float);
    for (const Image* block : pixelBlocks(kept)) {
        if (block->width != w.width() || block->height != kept.rows) throw BugError("kept rows of the wrong size");
        const auto* data = reinterpret_cast<const uint8_t*>(block->rgba.data());
        bytes.insert(bytes.end(), data, data + blockBytes);
    }
    return bytes;
}

std::optional<KeptTiles> readKeptTiles(const std::filesystem::path& path) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) return std::nullopt;
    const std::string name = path.string();
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(name + ": cannot read the kept tiles: " + std::strerror(errno));
    auto malformed = [&](const std::string& what) {
        return InputError(name + ": not a whole kept-tiles file (" + what + "); remove it to render from the start");
    };
    std::string magic, key, aovs;
    KeptTiles kept;
    KeptIdentity& id = kept.identity;
    PixelRect& w = id.window;
    if (!std::getline(in, magic) || magic != kMagic) throw malformed("no \"" + std::string(kMagic) + "\" line");
    if (!(in >> key) || key != "fingerprint" || !(in >> id.fingerprint)) throw malformed("fingerprint");
    if (!(in >> key) || key != "image" || !(in >> id.fullWidth >> id.fullHeight)) throw malformed("image");
    if (!(in >> key) || key != "window" || !(in >> w.x0 >> w.y0 >> w.x1 >> w.y1)) throw malformed("window");
    if (!(in >> key) || key != "aovs" || !(in >> aovs)) throw malformed("aovs");
    if (!(in >> key) || key != "rows" || !(in >> kept.rows)) throw malformed("rows");
    if (w.x0 >= w.x1 || w.y0 >= w.y1 || w.x1 > id.fullWidth || w.y1 > id.fullHeight || kept.rows == 0 ||
        kept.rows >= w.height())
        throw malformed("window or rows out of range");
    if (aovs != "none") {
        std::vector<std::string> names;
        std::stringstream list(aovs);
        for (std::string n; std::getline(list, n, ',');) names.push_back(n);
        id.aovs = aovSelection(names);
        if (aovText(id.aovs) != aovs) throw malformed("aovs");
    }
    if (in.get() != '\n' || in.get() != '\n') throw malformed("header");
    for (Image* block : {&kept.color, &kept.aovImages.normalDepth, &kept.aovImages.albedo}) {
        if (block != &kept.color && !id.aovs.any()) break;
        block->width = w.width();
        block->height = kept.rows;
        block->rgba.resize(size_t(w.width()) * kept.rows * 4);
        in.read(reinterpret_cast<char*>(block->rgba.data()), std::streamsize(block->rgba.size() * sizeof(float)));
        if (!in) throw malformed("pixels cut short");
    }
    if (in.peek() != std::char_traits<char>::eof()) throw malformed("bytes after the pixels");
    return kept;
}

void checkKeptTilesBelong(const KeptTiles& kept, const KeptIdentity& expected, const std::filesystem::path& path) {
    const KeptIdentity& id = kept.identity;
    std::string differs;
    if (id.fullWidth != expected.fullWidth || id.fullHeight != expected.fullHeight)
        differs = "a " + sizeText(id.fullWidth, id.fullHeight) + " image, this render is " +
                  sizeText(expected.fullWidth, expected.fullHeight);
    else if (id.window.x0 != expected.window.x0 || id.window.y0 != expected.window.y0 ||
             id.window.x1 != expected.window.x1 || id.window.y1 != expected.window.y1)
        differs = "the window " + windowText(id.window) + ", this render's is " + windowText(expected.window);
    else if (aovText(id.aovs) != aovText(expected.aovs))
        differs = "AOVs " + aovText(id.aovs) + ", this render's are " + aovText(expected.aovs);
    else if (id.fingerprint != expected.fingerprint)
        differs = "another scene or other options (fingerprint " + id.fingerprint + ", this render's is " +
                  expected.fingerprint + ")";
    if (!differs.empty())
        throw InputError(path.string() + ": the kept tiles are of " + differs +
                         "; remove the file or render without --continue");
}

KeptTiles keptAfter(const std::optional<KeptTiles>& before, const KeptIdentity& identity, const Image& rendered,
                    const AovImages& aovs, uint32_t rows) {
    KeptTiles now;
    now.identity = identity;
    now.rows = (before ? before->rows : 0) + rows;
    auto joined = [&](const Image* kept, const Image& image) {
        Image top = topRows(image, rows);
        return kept ? stacked(*kept, top) : top;
    };
    now.color = joined(before ? &before->color : nullptr, rendered);
    if (identity.aovs.any()) {
        now.aovImages.normalDepth = joined(before ? &before->aovImages.normalDepth : nullptr, aovs.normalDepth);
        now.aovImages.albedo = joined(before ? &before->aovImages.albedo : nullptr, aovs.albedo);
    }
    return now;
}

void putKeptRowsOnTop(const KeptTiles& kept, Image& image, AovImages& aovs) {
    image = stacked(kept.color, image);
    if (!kept.identity.aovs.any()) return;
    aovs.normalDepth = stacked(kept.aovImages.normalDepth, aovs.normalDepth);
    aovs.albedo = stacked(kept.aovImages.albedo, aovs.albedo);
}

}  // namespace rt
