#include "aov_files.h"

#include <algorithm>
#include <cctype>

namespace rt {
namespace {

bool isExr(const std::filesystem::path& path) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return ext == ".exr";
}

ImageFile emptyFile(const std::filesystem::path& path, const Image& like) {
    ImageFile file;
    file.path = path;
    file.width = like.width;
    file.height = like.height;
    return file;
}

// Channel names of each AOV; `prefix` is the layer name in a multi-layer EXR.
void appendDepth(ImageFile& f, const AovImages& a) { appendChannels(f, a.normalDepth, {"Z"}, {3}, Storage::Float); }
void appendNormal(ImageFile& f, const AovImages& a, const std::string& prefix) {
    appendChannels(f, a.normalDepth, {prefix + "X", prefix + "Y", prefix + "Z"}, {0, 1, 2}, Storage::Float);
}
void appendAlbedo(ImageFile& f, const AovImages& a, const std::string& prefix) {
    appendChannels(f, a.albedo, {prefix + "R", prefix + "G", prefix + "B"}, {0, 1, 2}, Storage::Float);
}

}  // namespace

const std::vector<std::string>& aovNames() {
    static const std::vector<std::string> names = {"depth", "normal", "albedo"};
    return names;
}

AovSelection aovSelection(const std::vector<std::string>& names) {
    AovSelection s;
    for (const std::string& n : names) {
        s.depth = s.depth || n == "depth";
        s.normal = s.normal || n == "normal";
        s.albedo = s.albedo || n == "albedo";
    }
    return s;
}

std::filesystem::path aovSidecarPath(const std::filesystem::path& output, const std::string& aov) {
    return output.parent_path() / (output.stem().string() + "." + aov + ".exr");
}

std::vector<ImageFile> outputFiles(const std::filesystem::path& output, const Image& color, const AovImages& aovs,
                                   const AovSelection& selection, const WriteOptions& options) {
    std::vector<ImageFile> files = {colorFile(output, color, options)};
    if (isExr(output)) {
        ImageFile& f = files.front();
        if (selection.depth) appendDepth(f, aovs);
        if (selection.normal) appendNormal(f, aovs, "N.");
        if (selection.albedo) appendAlbedo(f, aovs, "albedo.");
        return files;
    }
    if (selection.depth) {
        files.push_back(emptyFile(aovSidecarPath(output, "depth"), color));
        appendDepth(files.back(), aovs);
    }
    if (selection.normal) {
        files.push_back(emptyFile(aovSidecarPath(output, "normal"), color));
        appendNormal(files.back(), aovs, "");
    }
    if (selection.albedo) {
        files.push_back(emptyFile(aovSidecarPath(output, "albedo"), color));
        appendAlbedo(files.back(), aovs, "");
    }
    return files;
}

}  // namespace rt
