#include "stitch.h"

#include <algorithm>
#include <cstring>
#include <ctime>
#include <iostream>

#include <sys/stat.h>

#include "aov_files.h"
#include "atomic_write.h"
#include "band_identity.h"
#include "context.h"
#include "image.h"
#include "image_module.h"
#include "output_clash.h"
#include "render_report.h"
#include "source_date.h"

namespace rt {
namespace {

struct Band {
    std::string name;  // as given on the command line
    BandIdentity identity;
    AovSelection aovs;
    Image color;
    AovImages aovImages;
};

Band readBand(const std::string& name, const ImageModule& module) {
    ImageFile file;
    std::vector<std::pair<std::string, std::string>> attributes;
    std::string error;
    if (!module.decode(name, kBandAttributePrefix, file, attributes, error)) throw InputError(name + ": " + error);
    Band band{name, bandIdentityOf(attributes, name), {}, {}, {}};
    if (std::any_of(file.storage.begin(), file.storage.end(), [](Storage s) { return s != Storage::Float; }))
        throw InputError(name + ": channels stored as half floats (--exr-half); a band must hold float32 pixels, "
                                "so render bands without --exr-half and give it to stitch instead");
    const PixelRect& w = band.identity.window;
    if (file.width != w.width() || file.height != w.height())
        throw InputError(name + ": " + sizeText(file.width, file.height) + " pixels, but its window " +
                         windowText(w) + " is " + sizeText(w.width(), w.height()));
    band.aovs = readLayeredFile(file, band.color, band.aovImages);
    return band;
}

bool sameAovs(const AovSelection& a, const AovSelection& b) {
    return a.depth == b.depth && a.normal == b.normal && a.albedo == b.albedo;
}

// Every band of the first one's render, no two sharing a pixel.
void checkBandsBelong(const std::vector<Band>& bands) {
    const Band& first = bands.front();
    for (const Band& b : bands) {
        const BandIdentity& id = b.identity;
        auto refuse = [&](const std::string& what) {
            throw InputError(b.name + ": " + what + " than " + first.name + "; its bands do not belong together");
        };
        if (id.fullWidth != first.identity.fullWidth || id.fullHeight != first.identity.fullHeight)
            refuse("a band of a " + sizeText(id.fullWidth, id.fullHeight) + " image, not " +
                   sizeText(first.identity.fullWidth, first.identity.fullHeight) + " as");
        if (id.fingerprint != first.identity.fingerprint)
            refuse("a band of another scene or other options (fingerprint " + id.fingerprint + ", not " +
                   first.identity.fingerprint + ")");
        if (!sameAovs(b.aovs, first.aovs)) refuse("other AOVs");
    }
    for (size_t i = 0; i < bands.size(); ++i)
        for (size_t j = i + 1; j < bands.size(); ++j) {
            const PixelRect &a = bands[i].identity.window, &b = bands[j].identity.window;
            const PixelRect common{std::max(a.x0, b.x0), std::max(a.y0, b.y0), std::min(a.x1, b.x1), std::min(a.y1, b.y1)};
            if (common.x0 < common.x1 && common.y0 < common.y1)
                throw InputError(bands[j].name + ": overlaps " + bands[i].name + " in " + windowText(common) +
                                 " (x0,y0,x1,y1); each pixel must come from one band");
        }
}

// Without overlaps, the bands cover the image exactly when no row has a gap.
void checkBandsCover(const std::vector<Band>& bands) {
    const uint32_t width = bands.front().identity.fullWidth, height = bands.front().identity.fullHeight;
    for (uint32_t y = 0; y < height; ++y) {
        std::vector<std::pair<uint32_t, uint32_t>> spans;
        for (const Band& b : bands)
            if (b.identity.window.y0 <= y && y < b.identity.window.y1)
                spans.emplace_back(b.identity.window.x0, b.identity.window.x1);
        std::sort(spans.begin(), spans.end());
        uint32_t x = 0;
        for (const auto& [x0, x1] : spans) {
            if (x0 > x) break;
            x = x1;
        }
        if (x < width) {
            uint32_t gapEnd = width;
            for (const auto& [x0, x1] : spans)
                if (x0 > x) gapEnd = std::min(gapEnd, x0);
            throw InputError("the bands leave pixels " + windowText({x, y, gapEnd, y + 1}) + " (x0,y0,x1,y1) of the " +
                             sizeText(width, height) + " image uncovered; is a band missing?");
        }
    }
}

void paste(const Image& band, const PixelRect& window, Image& into) {
    for (uint32_t y = 0; y < window.height(); ++y)
        std::memcpy(into.pixel(window.x0, window.y0 + y), band.pixel(0, y), size_t(window.width()) * sizeof(float[4]));
}

Image blank(uint32_t width, uint32_t height) {
    Image image;
    image.width = width;
    image.height = height;
    image.rgba.assign(size_t(width) * height * 4, 0.0f);
    return image;
}

// The whole image's description, as a whole render on the bands' device
// writes it; its time is the bands' (their sum), unless any leaves it out.
ImageMetadata wholeImageMetadata(const std::vector<Band>& bands, std::optional<int64_t> sourceDate) {
    const BandIdentity& first = bands.front().identity;
    vk::DeviceInfo device;
    std::optional<double> seconds = 0.0;
    for (const Band& b : bands) {
        if (device.name.find(b.identity.device) == std::string::npos)
            device.name += (device.name.empty() ? "" : ", ") + b.identity.device;
        seconds = seconds && b.identity.seconds && !sourceDate ? std::optional(*seconds + *b.identity.seconds)
                                                               : std::nullopt;
    }
    RenderReport report;
    report.sceneFile = first.scene;
    report.width = report.fullWidth = first.fullWidth;
    report.height = report.fullHeight = first.fullHeight;
    report.region = PixelRect{0, 0, first.fullWidth, first.fullHeight};
    report.device = &device;
    const BandIdentity whole{first.fingerprint, first.fullWidth, first.fullHeight, report.region, first.scene,
                             device.name, seconds};
    return ImageMetadata{imageDescription(report, seconds), exifDateTime(sourceDate.value_or(std::time(nullptr))),
                         bandAttributes(whole)};
}

}  // namespace

void runStitch(const StitchArgs& args) {
    checkOutputPath(args.output);
    const std::optional<int64_t> sourceDate = sourceDateEpoch();
    const ImageModule module = loadImageModule();
    std::vector<Band> bands;
    for (const std::string& name : args.bands) bands.push_back(readBand(name, module));
    checkBandsBelong(bands);
    checkBandsCover(bands);
    const AovSelection aovs = bands.front().aovs;
    // Every output a file of its own, and none of them a band.
    std::vector<NamedOutput> outputs = {{args.output, "--output " + args.output}};
    for (const std::filesystem::path& sidecar : aovSidecarPaths(args.output, aovs)) {
        checkOutputPath(sidecar);
        outputs.push_back({sidecar, "AOV file " + sidecar.string()});
    }
    std::vector<OpenedInput> inputs;
    for (const Band& b : bands) {
        struct stat st {};
        if (::stat(b.name.c_str(), &st) == 0) inputs.push_back({uint64_t(st.st_dev), uint64_t(st.st_ino), "band " + b.name});
    }
    refuseClashingOutputs(outputs, inputs);

    const BandIdentity& first = bands.front().identity;
    Image whole = blank(first.fullWidth, first.fullHeight);
    AovImages aovImages;
    if (aovs.any()) aovImages = {blank(first.fullWidth, first.fullHeight), blank(first.fullWidth, first.fullHeight)};
    for (const Band& b : bands) {
        paste(b.color, b.identity.window, whole);
        if (!aovs.any()) continue;
        paste(b.aovImages.normalDepth, b.identity.window, aovImages.normalDepth);
        paste(b.aovImages.albedo, b.identity.window, aovImages.albedo);
    }
    const WriteOptions options = writeOptions(args.quality, args.exrHalf, wholeImageMetadata(bands, sourceDate));
    writeFilesAtomically(encodeImageFiles(outputFiles(args.output, whole, aovImages, aovs, options), options, &module));
    if (!args.quiet)
        std::cerr << "stitched " << bands.size() << (bands.size() == 1 ? " band" : " bands") << " into "
                  << sizeText(first.fullWidth, first.fullHeight) << " -> " << args.output << "\n";
}

}  // namespace rt
