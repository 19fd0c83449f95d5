// --region and --tile: a window's pixels must be bit-identical to the same
// crop of a full render, and n tiles rendered by GNU parallel and stitched by
// raytrace stitch must equal the full render exactly (pixels and bytes).
#include <cstring>
#include <fstream>
#include <iterator>

#include <gtest/gtest.h>

#include "cli_runner.h"

namespace rt::test {
namespace {

constexpr int kW = 64, kH = 49;  // 49 rows: not divisible by the tile count

std::vector<std::string> renderArgs(const std::string& out) {
    return {"render", (scenesDir() / "showcase.json").string(), "-o", out, "-q", "--width", std::to_string(kW),
            "--height", std::to_string(kH)};
}

// Rows [y0, y1) x columns [x0, x1) of `full`, bit for bit equal to `part`.
void expectCropEquals(const ReadImage& full, const ReadImage& part, int x0, int y0) {
    ASSERT_EQ(full.channels.size(), part.channels.size());
    const size_t nc = full.channels.size();
    int differing = 0;
    for (int y = 0; y < part.height; ++y)
        for (int x = 0; x < part.width; ++x)
            differing += std::memcmp(&full.values[((size_t(y + y0) * size_t(full.width)) + size_t(x + x0)) * nc],
                                     &part.values[(size_t(y) * size_t(part.width) + size_t(x)) * nc],
                                     nc * sizeof(float)) != 0;
    EXPECT_EQ(differing, 0) << "pixels differing from the full render's crop";
}

ReadImage selectChannels(const ReadImage& img, const std::vector<std::string>& names) {
    ReadImage out = img;
    out.channels = names;
    out.values.clear();
    for (size_t i = 0; i < size_t(img.width) * size_t(img.height); ++i)
        for (const std::string& ch : names)
            out.values.push_back(img.values[i * img.channels.size() + size_t(img.channel(ch))]);
    return out;
}

TEST(CliRegion, RegionEqualsTheCropOfAFullRender) {
    TempDir dir;
    ASSERT_EQ(runRaytrace(renderArgs("full.exr"), dir.path).exitCode, 0);
    std::vector<std::string> args = renderArgs("region.exr");
    args.insert(args.end(), {"--region", "13,7,50,41", "--aov", "depth,normal,albedo"});
    CliResult r = runRaytrace(args, dir.path);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    ReadImage region = readImage(dir.path / "region.exr");
    EXPECT_EQ(region.width, 50 - 13);
    EXPECT_EQ(region.height, 41 - 7);
    // The AOVs ride along to show they do not disturb the colour.
    expectCropEquals(readImage(dir.path / "full.exr"), selectChannels(region, {"R", "G", "B"}), 13, 7);
}

TEST(CliRegion, TilesRenderedByGnuParallelStitchToTheFullRender) {
    TempDir dir;
    const int n = 3;
    // Fixed metadata, so that the stitched file can be the full render's bytes.
    const std::string fixedDate = "SOURCE_DATE_EPOCH=1700000000";
    ASSERT_EQ(runRaytrace(renderArgs("full.exr"), dir.path, fixedDate).exitCode, 0);
    std::vector<std::string> words = {RT_GNU_PARALLEL, "--halt", "now,fail=1", raytraceBinary().string()};
    for (const std::string& a : renderArgs("tile_{}.exr")) words.push_back(a);
    words.insert(words.end(), {"--tile", "{}/3", ":::", "0", "1", "2"});
    CliResult par = runShell(fixedDate + " " + shellWords(words), dir.path);
    ASSERT_EQ(par.exitCode, 0) << par.err;
    // Band i holds rows [floor(i*H/n), floor((i+1)*H/n)).
    std::vector<std::string> stitch = {"stitch", "-o", "stitched.exr"};
    for (int i = 0; i < n; ++i) {
        int y0 = i * kH / n, y1 = (i + 1) * kH / n;
        ReadImage tile = readImage(dir.path / ("tile_" + std::to_string(i) + ".exr"));
        EXPECT_EQ(tile.width, kW);
        EXPECT_EQ(tile.height, y1 - y0) << "tile " << i;
        stitch.push_back("tile_" + std::to_string(i) + ".exr");
    }
    CliResult st = runRaytrace(stitch, dir.path, fixedDate);
    ASSERT_EQ(st.exitCode, 0) << st.err;
    ReadImage stitched = readImage(dir.path / "stitched.exr");
    ReadImage full = readImage(dir.path / "full.exr");
    ASSERT_EQ(stitched.width, kW);
    ASSERT_EQ(stitched.height, kH);
    expectCropEquals(full, stitched, 0, 0);
    auto bytes = [&](const char* name) {
        std::ifstream in(dir.path / name, std::ios::binary);
        return std::string(std::istreambuf_iterator<char>(in), {});
    };
    EXPECT_TRUE(bytes("stitched.exr") == bytes("full.exr")) << "the stitched file is not the full render's bytes";
}

struct BadWindow {
    std::string flag, value, message;
};

void PrintTo(const BadWindow& w, std::ostream* os) { *os << w.flag << " " << w.value; }

class CliBadWindow : public ::testing::TestWithParam<BadWindow> {};

TEST_P(CliBadWindow, IsAUsageErrorThatWritesNothing) {
    TempDir dir;
    std::vector<std::string> args = renderArgs("out.png");
    args.insert(args.end(), {GetParam().flag, GetParam().value});
    CliResult r = runRaytrace(args, dir.path);
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(GetParam().message), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir.path / "out.png"));
}

INSTANTIATE_TEST_SUITE_P(
    Windows, CliBadWindow,
    ::testing::Values(BadWindow{"--region", "0,0,65,10", "x1 <= 64"}, BadWindow{"--region", "5,5,5,9", "x0 < x1"},
                      BadWindow{"--region", "1,2,3", "x0,y0,x1,y1"}, BadWindow{"--region", "-1,0,4,4", "x0,y0,x1,y1"},
                      BadWindow{"--tile", "3/3", "i < n"}, BadWindow{"--tile", "0/50", "n <= 49"},
                      BadWindow{"--tile", "1-3", "i/n"}),
    [](const auto& testInfo) { return "case" + std::to_string(testInfo.index); });

TEST(CliRegion, RegionAndTileTogetherAreRejected) {
    TempDir dir;
    std::vector<std::string> args = renderArgs("out.png");
    args.insert(args.end(), {"--region", "0,0,4,4", "--tile", "0/2"});
    EXPECT_EQ(runRaytrace(args, dir.path).exitCode, 2);
}

}  // namespace
}  // namespace rt::test
