// The identities that bands and kept tiles carry, without a device: the
// kept-tiles file read back bit for bit and refused when cut or foreign, the
// band attributes read back and refused when missing or malformed, and the
// fingerprint changing with whatever changes a pixel and nothing else.
#include <bit>
#include <climits>
#include <limits>

#include <gtest/gtest.h>

#include "atomic_write.h"
#include "band_identity.h"
#include "error.h"
#include "kept_tiles.h"
#include "scene_loader.h"

namespace rt {
namespace {

namespace fs = std::filesystem;

Image filled(uint32_t width, uint32_t height, float first) {
    Image image;
    image.width = width;
    image.height = height;
    for (size_t i = 0; i < size_t(width) * height * 4; ++i) image.rgba.push_back(first + float(i) * 0.25f);
    return image;
}

KeptTiles sampleKept() {
    KeptTiles kept;
    kept.identity = KeptIdentity{"0123456789abcdef", 40, 30, PixelRect{5, 10, 25, 30}, aovSelection({"depth", "albedo"})};
    kept.rows = 7;
    kept.color = filled(20, 7, -1.0f);
    // Values a text format would not keep: a NaN payload, a denormal, -0, infinity.
    kept.color.rgba[0] = std::bit_cast<float>(0x7fc01234u);
    kept.color.rgba[1] = std::numeric_limits<float>::denorm_min();
    kept.color.rgba[2] = -0.0f;
    kept.color.rgba[3] = std::numeric_limits<float>::infinity();
    kept.aovImages.normalDepth = filled(20, 7, 3.0f);
    kept.aovImages.albedo = filled(20, 7, 0.5f);
    return kept;
}

struct TempDir {
    fs::path path = fs::temp_directory_path() / ("kept_tiles_test_" + std::to_string(::getpid()));
    TempDir() { fs::create_directories(path); }
    ~TempDir() { fs::remove_all(path); }
};

void writeBytes(const fs::path& path, const std::vector<uint8_t>& bytes) { writeFilesAtomically({{path, bytes}}); }

std::vector<uint8_t> bitsOf(const Image& image) {
    const auto* data = reinterpret_cast<const uint8_t*>(image.rgba.data());
    return {data, data + image.rgba.size() * sizeof(float)};
}

TEST(KeptTiles, AreReadBackBitForBit) {
    TempDir dir;
    const KeptTiles kept = sampleKept();
    writeBytes(dir.path / ".k.png.partial", keptTilesBytes(kept));
    std::optional<KeptTiles> back = readKeptTiles(dir.path / ".k.png.partial");
    ASSERT_TRUE(back);
    EXPECT_EQ(back->identity.fingerprint, kept.identity.fingerprint);
    EXPECT_EQ(back->identity.fullWidth, 40u);
    EXPECT_EQ(back->identity.fullHeight, 30u);
    EXPECT_EQ(back->identity.window.x0, 5u);
    EXPECT_EQ(back->identity.window.y1, 30u);
    EXPECT_TRUE(back->identity.aovs.depth && back->identity.aovs.albedo && !back->identity.aovs.normal);
    EXPECT_EQ(back->rows, 7u);
    EXPECT_EQ(bitsOf(back->color), bitsOf(kept.color));
    EXPECT_EQ(bitsOf(back->aovImages.normalDepth), bitsOf(kept.aovImages.normalDepth));
    EXPECT_EQ(bitsOf(back->aovImages.albedo), bitsOf(kept.aovImages.albedo));
    checkKeptTilesBelong(*back, kept.identity, dir.path / ".k.png.partial");  // its own render: no throw
}

TEST(KeptTiles, NoFileIsNothingKept) {
    TempDir dir;
    EXPECT_FALSE(readKeptTiles(dir.path / ".absent.png.partial"));
}

std::string inputErrorOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const InputError& e) {
        return e.what();
    }
    return "(no InputError)";
}

TEST(KeptTiles, ACutOrAlteredFileIsRefusedNamingIt) {
    TempDir dir;
    const std::vector<uint8_t> bytes = keptTilesBytes(sampleKept());
    const fs::path path = dir.path / ".k.png.partial";
    auto refusal = [&](std::vector<uint8_t> altered) {
        writeBytes(path, altered);
        return inputErrorOf([&] { readKeptTiles(path); });
    };
    const std::string prefix = path.string() + ": not a whole kept-tiles file (";
    EXPECT_EQ(refusal({bytes.begin(), bytes.end() - 1}), prefix + "pixels cut short); remove it to render from the start");
    std::vector<uint8_t> longer = bytes;
    longer.push_back(0);
    EXPECT_EQ(refusal(longer), prefix + "bytes after the pixels); remove it to render from the start");
    std::vector<uint8_t> other = bytes;
    other[0] = 'R';
    EXPECT_EQ(refusal(other).rfind(prefix + "no \"raytrace kept tiles 1\" line)", 0), 0u);
    // Every row kept would leave nothing to continue: not a file a stop writes.
    KeptTiles all = sampleKept();
    all.identity.window.y0 = 23;
    EXPECT_EQ(refusal(keptTilesBytes(all)), prefix + "window or rows out of range); remove it to render from the start");
}

TEST(KeptTiles, OfAnotherRenderAreRefusedNamingWhatDiffers) {
    const KeptTiles kept = sampleKept();
    auto refusal = [&](KeptIdentity expected) {
        return inputErrorOf([&] { checkKeptTilesBelong(kept, expected, ".k.png.partial"); });
    };
    const std::string tail = "; remove the file or render without --continue";
    KeptIdentity size = kept.identity;
    size.fullWidth = 41;
    EXPECT_EQ(refusal(size), ".k.png.partial: the kept tiles are of a 40x30 image, this render is 41x30" + tail);
    KeptIdentity window = kept.identity;
    window.window.x1 = 24;
    EXPECT_EQ(refusal(window), ".k.png.partial: the kept tiles are of the window 5,10,25,30, this render's is 5,10,24,30" + tail);
    KeptIdentity aovs = kept.identity;
    aovs.aovs.normal = true;
    EXPECT_EQ(refusal(aovs), ".k.png.partial: the kept tiles are of AOVs depth,albedo, this render's are depth,normal,albedo" + tail);
    KeptIdentity scene = kept.identity;
    scene.fingerprint = "fedcba9876543210";
    EXPECT_EQ(refusal(scene), ".k.png.partial: the kept tiles are of another scene or other options (fingerprint "
                              "0123456789abcdef, this render's is fedcba9876543210)" + tail);
}

TEST(KeptTiles, LiveBesideTheOutputEvenForTheLongestName) {
    EXPECT_EQ(keptTilesPath("out.png"), fs::path(".out.png.partial"));
    EXPECT_EQ(keptTilesPath("renders/a.b.exr"), fs::path("renders/.a.b.exr.partial"));
    const std::string longest(NAME_MAX - 4, 'x');
    const fs::path kept = keptTilesPath("dir/" + longest + ".png");
    EXPECT_EQ(kept.parent_path(), fs::path("dir"));
    EXPECT_LE(kept.filename().string().size(), size_t(NAME_MAX));
    EXPECT_TRUE(kept.filename().string().ends_with(".png.partial"));
    EXPECT_NE(keptTilesPath("dir/" + longest + ".png"), keptTilesPath("dir/" + std::string(NAME_MAX - 4, 'y') + ".png"));
}

TEST(BandIdentity, AttributesReadBack) {
    const BandIdentity band{"0123456789abcdef", 640, 480, PixelRect{0, 160, 640, 320}, "scenes/a.json", "llvmpipe", 1.25};
    const BandIdentity back = bandIdentityOf(bandAttributes(band), "b.exr");
    EXPECT_EQ(back.fingerprint, band.fingerprint);
    EXPECT_EQ(back.fullWidth, 640u);
    EXPECT_EQ(back.fullHeight, 480u);
    EXPECT_EQ(back.window.y0, 160u);
    EXPECT_EQ(back.window.y1, 320u);
    EXPECT_EQ(back.scene, "scenes/a.json");
    EXPECT_EQ(back.device, "llvmpipe");
    EXPECT_EQ(back.seconds, 1.25);
    BandIdentity reproducible = band;
    reproducible.seconds.reset();
    EXPECT_FALSE(bandIdentityOf(bandAttributes(reproducible), "b.exr").seconds);
}

TEST(BandIdentity, MissingOrMalformedAttributesAreRefusedNamingThem) {
    const BandIdentity band{"0123456789abcdef", 640, 480, PixelRect{0, 160, 640, 320}, "a.json", "dev", std::nullopt};
    auto without = [&](const std::string& name) {
        auto attributes = bandAttributes(band);
        std::erase_if(attributes, [&](const auto& a) { return a.first == name; });
        return inputErrorOf([&] { bandIdentityOf(attributes, "b.exr"); });
    };
    EXPECT_EQ(without("raytrace:window"), "b.exr: no raytrace:window attribute: not a band of a raytrace render "
                                          "(render bands with --tile or --region to .exr)");
    auto with = [&](const std::string& name, const std::string& value) {
        auto attributes = bandAttributes(band);
        for (auto& a : attributes)
            if (a.first == name) a.second = value;
        return inputErrorOf([&] { bandIdentityOf(attributes, "b.exr"); });
    };
    EXPECT_EQ(with("raytrace:window", "0 160 641 320"), "b.exr: malformed raytrace:window attribute \"0 160 641 320\"");
    EXPECT_EQ(with("raytrace:window", "0 160 640"), "b.exr: malformed raytrace:window attribute \"0 160 640\"");
    EXPECT_EQ(with("raytrace:image", "640 0"), "b.exr: malformed raytrace:image attribute \"640 0\"");
}

std::string fingerprintOf(const std::string& text) {
    const Scene scene = parseScene(text, "test.json", ".").scene;
    return renderFingerprint(packScene(scene, {}), scene);
}

const std::string kScene = R"({"version": 1,
  "camera": {"eye": [0, 3, -6], "look_at": [0, 0.5, 0], "fov_y_deg": 45},
  "render": {"width": 64, "height": 48, "max_depth": 2},
  "lights": [{"type": "point", "position": [0, 6, 0]}],
  "materials": {"ball": {"kd": [0.8, 0.25, 0.2], "reflectivity": 0.5}},
  "objects": [{"type": "sphere", "center": [0, 1.5, 0], "radius": 0.8, "material": "ball"}]})";

std::string replaced(std::string text, const std::string& from, const std::string& to) {
    const size_t at = text.find(from);
    if (at == std::string::npos) throw BugError("test scene lacks " + from);
    return text.replace(at, from.size(), to);
}

TEST(Fingerprint, ChangesWithWhatChangesAPixelAndNothingElse) {
    const std::string same = fingerprintOf(kScene);
    EXPECT_EQ(same.size(), 16u);
    EXPECT_EQ(fingerprintOf(kScene), same);
    // Whitespace and key order are not the scene.
    EXPECT_EQ(fingerprintOf(replaced(kScene, R"("radius": 0.8, "material": "ball")", R"("material": "ball",   "radius": 0.8)")), same);
    for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
             {"[0, 6, 0]", "[0, 6.001, 0]"},             // a light moved
             {"\"width\": 64", "\"width\": 65"},         // the image size
             {"\"max_depth\": 2", "\"max_depth\": 3"},   // the ray tree
             {"[0.8, 0.25, 0.2]", "[0.8, 0.25, 0.21]"},  // a material
             {"\"fov_y_deg\": 45", "\"fov_y_deg\": 46"}, // the camera
             {"\"max_depth\": 2", "\"max_depth\": 2, \"samples\": 2"}}) {
        SCOPED_TRACE(to);
        EXPECT_NE(fingerprintOf(replaced(kScene, from, to)), same);
    }
}

// Options that change only speed, statistics or which AOV files are written
// (--accel, --stats, --no-specialize, --aov) leave every pixel as it is.
TEST(Fingerprint, IgnoresOptionsThatChangeNoPixel) {
    const Scene scene = parseScene(kScene, "test.json", ".").scene;
    const std::string plain = renderFingerprint(packScene(scene, {}), scene);
    for (PackOptions options : {PackOptions{.accel = Accel::Bvh}, PackOptions{.countRays = true},
                                PackOptions{.specialize = false}, PackOptions{.writeAovs = true}})
        EXPECT_EQ(renderFingerprint(packScene(scene, options), scene), plain);
}

}  // namespace
}  // namespace rt
