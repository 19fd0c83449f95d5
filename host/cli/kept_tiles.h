// The finished rows of an interrupted render, kept beside its output in
// ".NAME.partial" (for out.png: .out.png.partial) so that `render --continue`
// renders only the rest. The file is the renderer's own: a text header, then
// the rows' linear float pixels as the tiles left them (no encoding, so they
// are written within the stop's promptness and read back bit for bit):
//
//     raytrace kept tiles 1
//     fingerprint <renderFingerprint>
//     image W H
//     window x0 y0 x1 y1
//     aovs depth,normal,albedo | none
//     rows N
//     <empty line>
//     N x (x1 - x0) RGBA float32 colour pixels, then with AOVs as many
//     normal+depth and as many albedo pixels (renderer.h's AovImages), in
//     this machine's byte order
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "aov_files.h"
#include "image.h"
#include "pixel_rect.h"

namespace rt {

// What a render's kept tiles must match: one scene, size and set of options.
struct KeptIdentity {
    std::string fingerprint;  // renderFingerprint (band_identity.h)
    uint32_t fullWidth = 0, fullHeight = 0;
    PixelRect window;  // the render's --region/--tile window, or the whole image
    AovSelection aovs;
};

struct KeptTiles {
    KeptIdentity identity;
    uint32_t rows = 0;    // finished rows from the window's top, fewer than all
    Image color;          // window width x rows
    AovImages aovImages;  // the same size, when identity.aovs.any()
};

std::filesystem::path keptTilesPath(const std::filesystem::path& output);

std::vector<uint8_t> keptTilesBytes(const KeptTiles& kept);

// The kept tiles at `path`, or none when there is no such file. InputError
// "PATH: ..." when it cannot be read or is not a whole kept-tiles file.
std::optional<KeptTiles> readKeptTiles(const std::filesystem::path& path);

// Refuses (InputError "PATH: ...", naming what differs) kept tiles of another
// render than `expected`.
void checkKeptTilesBelong(const KeptTiles& kept, const KeptIdentity& expected, const std::filesystem::path& path);

// What a render stopped again keeps: the rows kept `before` (if any), then
// the top `rows` rows of the image (and AOVs) it rendered below them.
KeptTiles keptAfter(const std::optional<KeptTiles>& before, const KeptIdentity& identity, const Image& rendered,
                    const AovImages& aovs, uint32_t rows);

// A continued render's window: the kept rows, then those rendered now.
void putKeptRowsOnTop(const KeptTiles& kept, Image& image, AovImages& aovs);

}  // namespace rt
