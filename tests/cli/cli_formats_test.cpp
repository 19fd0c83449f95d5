// Output formats chosen by extension, read back through OpenImageIO: size,
// channel storage, metadata, and a background pixel whose value follows from
// the scene (linear for float formats, the IEC 61966-2-1 sRGB curve for 8-bit).
#include <cmath>

#include <gtest/gtest.h>

#include "cli_runner.h"

namespace rt::test {
namespace {

constexpr float kBackground[3] = {0.2f, 0.5f, 0.05f};

// A small sphere in the middle; the corner pixels see only the background.
const char* kScene = R"({"camera": {"eye": [0, 0, 0], "look_at": [0, 0, 1], "fov_y_deg": 30},
  "render": {"width": 24, "height": 16, "background": [0.2, 0.5, 0.05]},
  "lights": [{"type": "point", "position": [0, 5, 0]}],
  "materials": {"m": {"kd": [0.8, 0.1, 0.1]}},
  "objects": [{"type": "sphere", "center": [0, 0, 10], "radius": 1, "material": "m"}]})";

// The sRGB transfer function written from the standard, not from the renderer.
double srgb8(double linear) {
    double v = linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1.0 / 2.4) - 0.055;
    return std::round(v * 255.0);
}

struct FormatCase {
    std::string file;
    std::vector<std::string> extraArgs;
    std::string storage;   // OIIO's channel format name
    bool encodedSrgb;
    double tolerance;      // in the read-back unit: 8-bit levels or linear value
    bool hasMetadata;
};

void PrintTo(const FormatCase& c, std::ostream* os) {
    *os << c.file;
    for (const std::string& a : c.extraArgs) *os << " " << a;
}

class CliFormats : public ::testing::TestWithParam<FormatCase> {};

TEST_P(CliFormats, ReadsBackWithSizeStorageAndBackgroundColour) {
    const FormatCase& c = GetParam();
    TempDir dir;
    writeText(dir.path / "scene.json", kScene);
    std::vector<std::string> args = {"render", "scene.json", "-o", c.file, "--quiet"};
    args.insert(args.end(), c.extraArgs.begin(), c.extraArgs.end());
    CliResult r = runRaytrace(args, dir.path);
    ASSERT_EQ(r.exitCode, 0) << r.err;

    ReadImage img = readImage(dir.path / c.file);
    EXPECT_EQ(img.width, 24);
    EXPECT_EQ(img.height, 16);
    ASSERT_EQ(img.channels, (std::vector<std::string>{"R", "G", "B"}));
    for (const std::string& f : img.formats) EXPECT_EQ(f, c.storage) << c.file;
    const char* names[3] = {"R", "G", "B"};
    for (int ch = 0; ch < 3; ++ch) {
        double expected = c.encodedSrgb ? srgb8(kBackground[ch]) : kBackground[ch];
        double got = c.encodedSrgb ? std::round(img.at(0, 0, names[ch]) * 255.0) : img.at(0, 0, names[ch]);
        EXPECT_NEAR(got, expected, c.tolerance) << c.file << " channel " << names[ch];
    }
    if (c.hasMetadata) {
        EXPECT_NE(img.software.find("raytrace"), std::string::npos) << c.file;
        EXPECT_NE(img.description.find("scene.json"), std::string::npos) << c.file << ": " << img.description;
        EXPECT_NE(img.description.find(" s on "), std::string::npos) << "render time missing: " << img.description;
    }
}

INSTANTIATE_TEST_SUITE_P(
    Extensions, CliFormats,
    ::testing::Values(FormatCase{"out.png", {}, "uint8", true, 0, true},
                      FormatCase{"out.tif", {}, "uint8", true, 0, true},
                      FormatCase{"out.ppm", {}, "uint8", true, 0, false},
                      // JPEG is lossy; a flat corner keeps within a couple of levels.
                      FormatCase{"out.jpg", {"--quality", "98"}, "uint8", true, 2, true},
                      FormatCase{"out.exr", {}, "float", false, 0, true},
                      // half has an 11-bit significand: relative error below 2^-11.
                      FormatCase{"out.exr", {"--exr-half"}, "half", false, 0.5 * 0.5 / 1024, true},
                      // RGBE: 8-bit mantissas under one shared exponent, a step of 1/256 for a largest channel in [0.5, 1).
                      FormatCase{"out.hdr", {}, "float", false, 2.0 / 256, false}),
    [](const auto& testInfo) {
        std::string name = testInfo.param.file.substr(4) + (testInfo.param.extraArgs.empty() ? "" : "_opt");
        return name;
    });

TEST(CliFormats, JpegQualityChangesTheFile) {
    TempDir dir;
    writeText(dir.path / "scene.json", kScene);
    ASSERT_EQ(runRaytrace({"render", "scene.json", "-o", "low.jpg", "-q", "--quality", "5"}, dir.path).exitCode, 0);
    ASSERT_EQ(runRaytrace({"render", "scene.json", "-o", "high.jpg", "-q", "--quality", "100"}, dir.path).exitCode, 0);
    EXPECT_LT(std::filesystem::file_size(dir.path / "low.jpg"), std::filesystem::file_size(dir.path / "high.jpg"));
}

}  // namespace
}  // namespace rt::test
