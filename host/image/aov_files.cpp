#include "aov_files.h"

#include <algorithm>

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

// Each AOV's channels, the components of its AOV image they hold, and the
// layer that prefixes them inside a colour EXR (N.X, albedo.R) rather than in
// a sidecar file of their own (X, R).
struct AovLayout {
    const char* aov;
    const char* layer;
    std::vector<std::string> channels;
    std::vector<int> components;
    Image AovImages::*image;
};

const std::vector<AovLayout>& aovLayouts() {
    static const std::vector<AovLayout> layouts = {
        {"depth", "", {"Z"}, {3}, &AovImages::normalDepth},
        {"normal", "N.", {"X", "Y", "Z"}, {0, 1, 2}, &AovImages::normalDepth},
        {"albedo", "albedo.", {"R", "G", "B"}, {0, 1, 2}, &AovImages::albedo},
    };
    return layouts;
}

std::vector<std::string> channelNames(const AovLayout& layout, bool layered) {
    std::vector<std::string> names;
    for (const std::string& c : layout.channels) names.push_back((layered ? layout.layer : "") + c);
    return names;
}

void appendAov(ImageFile& f, const AovImages& a, const std::string& aov, bool layered) {
    for (const AovLayout& layout : aovLayouts())
        if (aov == layout.aov)
            appendChannels(f, a.*layout.image, channelNames(layout, layered), layout.components, Storage::Float);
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
    std::vector<ImageFile> files;
    files.push_back(colorFile(output, color, options));  // moved, not copied as from an initializer list
    const bool layered = isExr(output);
    for (const std::string& aov : selectedAovs(selection)) {
        if (!layered) files.push_back(emptyFile(aovSidecarPath(output, aov), color));
        appendAov(files.back(), aovs, aov, layered);
    }
    return files;
}

}  // namespace rt

namespace rt {

std::vector<std::string> layeredChannels(const AovSelection& selection) {
    std::vector<std::string> names = {"R", "G", "B"};
    for (const std::string& aov : selectedAovs(selection))
        for (const AovLayout& layout : aovLayouts())
            if (aov == layout.aov)
                for (const std::string& c : channelNames(layout, true)) names.push_back(c);
    return names;
}

AovSelection readLayeredFile(const ImageFile& file, Image& color, AovImages& aovs) {
    std::vector<std::string> present;
    for (const AovLayout& layout : aovLayouts()) {
        const std::vector<std::string> names = channelNames(layout, true);
        if (std::find(file.channels.begin(), file.channels.end(), names.front()) != file.channels.end())
            present.push_back(layout.aov);
    }
    const AovSelection selection = aovSelection(present);
    if (file.channels != layeredChannels(selection))
        throw InputError(file.path.string() + ": channels are not those of a raytrace render (R, G, B and its AOVs)");
    const size_t count = file.channels.size(), pixels = size_t(file.width) * file.height;
    auto channel = [&](size_t c, Image& into, int component) {
        for (size_t i = 0; i < pixels; ++i) into.rgba[i * 4 + size_t(component)] = file.values[i * count + c];
    };
    for (Image* image : {&color, &aovs.normalDepth, &aovs.albedo}) {
        image->width = file.width;
        image->height = file.height;
        image->rgba.assign(pixels * 4, image == &color ? 1.0f : 0.0f);
    }
    for (int c = 0; c < 3; ++c) channel(size_t(c), color, c);
    size_t next = 3;
    for (const std::string& aov : selectedAovs(selection))
        for (const AovLayout& layout : aovLayouts())
            if (aov == layout.aov)
                for (int component : layout.components) channel(next++, aovs.*layout.image, component);
    return selection;
}

}  // namespace rt
