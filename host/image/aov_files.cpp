#include "aov_files.h"

#include "file_extension.h"

namespace rt {
namespace {

bool isExr(const std::filesystem::path& path) { return lowerExtension(path) == ".exr"; }

ImageFile emptyFile(const std::filesystem::path& path, const Image& like) {
    ImageFile file;
    file.path = path;
    file.width = like.width;
    file.height = like.height;
    return file;
}

std::vector<std::string> selectedAovs(const AovSelection& s) {
    std::vector<std::string> names;
    if (s.depth) names.push_back("depth");
    if (s.normal) names.push_back("normal");
    if (s.albedo) names.push_back("albedo");
    return names;
}

// The AOV's channels; `layered` names them as layers inside a colour EXR
// (N.X, albedo.R) rather than as a sidecar file's own channels (X, R).
void appendAov(ImageFile& f, const AovImages& a, const std::string& aov, bool layered) {
    if (aov == "depth") appendChannels(f, a.normalDepth, {"Z"}, {3}, Storage::Float);
    const std::string normal = layered ? "N." : "", albedo = layered ? "albedo." : "";
    if (aov == "normal")
        appendChannels(f, a.normalDepth, {normal + "X", normal + "Y", normal + "Z"}, {0, 1, 2}, Storage::Float);
    if (aov == "albedo")
        appendChannels(f, a.albedo, {albedo + "R", albedo + "G", albedo + "B"}, {0, 1, 2}, Storage::Float);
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

std::vector<std::filesystem::path> aovSidecarPaths(const std::filesystem::path& output,
                                                   const AovSelection& selection) {
    std::vector<std::filesystem::path> paths;
    if (isExr(output)) return paths;
    for (const std::string& aov : selectedAovs(selection)) paths.push_back(aovSidecarPath(output, aov));
    return paths;
}

std::vector<ImageFile> outputFiles(const std::filesystem::path& output, const Image& color, const AovImages& aovs,
                                   const AovSelection& selection, const WriteOptions& options) {
    std::vector<ImageFile> files = {colorFile(output, color, options)};
    const bool layered = isExr(output);
    for (const std::string& aov : selectedAovs(selection)) {
        if (!layered) files.push_back(emptyFile(aovSidecarPath(output, aov), color));
        appendAov(files.back(), aovs, aov, layered);
    }
    return files;
}

}  // namespace rt
