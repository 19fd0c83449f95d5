// Arbitrary output variables (depth, normal, albedo of the primary hit) and the
// files they go to: extra float32 channels of an .exr output, or float32 .exr
// files beside an 8-bit or .hdr image.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "image.h"

namespace rt {

// Per pixel, as the render kernel writes them (RT_AOV_* in host_device.h).
struct AovImages {
    Image normalDepth;  // rgb unit geometric normal facing the eye, a Euclidean distance from the eye
    Image albedo;       // rgb kd of the hit material
};

struct AovSelection {
    bool depth = false, normal = false, albedo = false;
    bool any() const { return depth || normal || albedo; }
};

// The names --aov accepts, in the order channels are written.
const std::vector<std::string>& aovNames();
AovSelection aovSelection(const std::vector<std::string>& names);

// Where an AOV goes when the image format has no room for it: out.png ->
// out.depth.exr (channel Z), out.normal.exr (X, Y, Z), out.albedo.exr (R, G, B).
std::filesystem::path aovSidecarPath(const std::filesystem::path& output, const std::string& aov);
// The sidecars a render of `output` with `selection` writes (none for .exr).
std::vector<std::filesystem::path> aovSidecarPaths(const std::filesystem::path& output, const AovSelection& selection);

// Every file one render writes. For .exr: one file, colour R,G,B plus Z,
// N.X,N.Y,N.Z and albedo.R,albedo.G,albedo.B (OpenEXR layer.channel naming),
// AOV channels float32 even when the colour is half. Otherwise the colour file
// and one sidecar per selected AOV.
std::vector<ImageFile> outputFiles(const std::filesystem::path& output, const Image& color, const AovImages& aovs,
                                   const AovSelection& selection, const WriteOptions& options);

// The channels of a colour EXR with these AOVs, in the order outputFiles writes them.
std::vector<std::string> layeredChannels(const AovSelection& selection);

// A colour EXR's pixels read back (outputFiles' layout, decoded into
// `file`): its colour (alpha 1) and AOV images, and which AOVs it holds.
// InputError "PATH: ..." when its channels are not such a file's.
AovSelection readLayeredFile(const ImageFile& file, Image& color, AovImages& aovs);

}  // namespace rt
