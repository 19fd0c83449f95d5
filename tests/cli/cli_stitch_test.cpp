// raytrace stitch: the bands of a --tile or --region farm, assembled, must be
// the very bytes a whole render writes (the independent oracle: that render),
// in every format and with every AOV; bands that do not belong together are
// refused with exit 2, naming the band, and nothing is written.
#include <algorithm>
#include <fstream>
#include <iterator>

#include <gtest/gtest.h>

#include "cli_runner.h"

namespace rt::test {
namespace {

constexpr int kW = 61, kH = 47;  // not divisible by the band counts
// Fixed metadata, so that two renders of one image write the same bytes.
const std::string kFixedDate = "SOURCE_DATE_EPOCH=1700000000";

std::vector<std::string> renderArgs(const std::string& scene, const std::string& out,
                                    const std::vector<std::string>& more = {}, int width = kW) {
    std::vector<std::string> args = {"render", (scenesDir() / scene).string(), "-o", out, "-q",
                                     "--width", std::to_string(width), "--height", std::to_string(kH)};
    args.insert(args.end(), more.begin(), more.end());
    return args;
}

std::string bytesOf(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

void render(const std::vector<std::string>& args, const std::filesystem::path& dir) {
    CliResult r = runRaytrace(args, dir, kFixedDate);
    ASSERT_EQ(r.exitCode, 0) << r.err;
}

// Every file a render of OUT writes, for comparison: OUT and its AOV sidecars.
std::vector<std::string> filesOf(const std::string& out) {
    if (out.ends_with(".exr")) return {out};
    std::vector<std::string> files = {out};
    for (const char* aov : {".depth.exr", ".normal.exr", ".albedo.exr"})
        files.push_back(out.substr(0, out.rfind('.')).append(aov));
    return files;
}

const std::vector<std::string> kAovs = {"--aov", "depth,normal,albedo"};

TEST(CliStitch, BandsStitchToTheWholeRendersBytesInEveryFormat) {
    TempDir dir;
    for (int i = 0; i < 3; ++i) {
        std::vector<std::string> more = kAovs;
        more.insert(more.end(), {"--tile", std::to_string(i) + "/3"});
        render(renderArgs("showcase.json", "band" + std::to_string(i) + ".exr", more), dir.path);
    }
    for (const std::string ext : {"png", "jpg", "tif", "ppm", "exr", "hdr"}) {
        SCOPED_TRACE(ext);
        render(renderArgs("showcase.json", "whole." + ext, kAovs), dir.path);
        // Bands in any order.
        CliResult r = runRaytrace({"stitch", "band2.exr", "band0.exr", "band1.exr", "-o", "stitched." + ext, "-q"},
                                  dir.path, kFixedDate);
        ASSERT_EQ(r.exitCode, 0) << r.err;
        const std::vector<std::string> whole = filesOf("whole." + ext), stitched = filesOf("stitched." + ext);
        for (size_t f = 0; f < whole.size(); ++f) {
            const std::string expected = bytesOf(dir.path / whole[f]);
            ASSERT_FALSE(expected.empty()) << whole[f];
            EXPECT_TRUE(bytesOf(dir.path / stitched[f]) == expected) << stitched[f] << " differs from " << whole[f];
        }
    }
}

TEST(CliStitch, RegionsOfAnAdaptiveRenderStitchToTheWholeRender) {
    // Four windows of unequal size meeting inside the image: adaptive
    // anti-aliasing looks at neighbours across every edge between them.
    TempDir dir;
    const std::vector<std::string> sampling = {"--samples", "3", "--aa-threshold", "0.05", "--aov", "depth"};
    const std::string mx = "23", my = "30", w = std::to_string(kW), h = std::to_string(kH);
    const std::vector<std::string> regions = {"0,0," + mx + "," + my, mx + ",0," + w + "," + my,
                                              "0," + my + "," + mx + "," + h, mx + "," + my + "," + w + "," + h};
    std::vector<std::string> stitch = {"stitch", "-o", "stitched.exr"};
    for (size_t i = 0; i < regions.size(); ++i) {
        std::vector<std::string> more = sampling;
        more.insert(more.end(), {"--region", regions[i]});
        const std::string band = std::string("r").append(std::to_string(i)).append(".exr");
        render(renderArgs("showcase.json", band, more), dir.path);
        stitch.push_back(band);
    }
    render(renderArgs("showcase.json", "whole.exr", sampling), dir.path);
    CliResult r = runRaytrace(stitch, dir.path, kFixedDate);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_TRUE(bytesOf(dir.path / "stitched.exr") == bytesOf(dir.path / "whole.exr"));
}

struct Misfit {
    std::string name;
    std::vector<std::string> bands;  // the stitch's inputs, of those made below
    std::string message;             // what the error must say
};

void PrintTo(const Misfit& m, std::ostream* os) { *os << m.name; }

class CliStitchRefuses : public ::testing::TestWithParam<Misfit> {};

TEST_P(CliStitchRefuses, BandsThatDoNotBelongTogether) {
    TempDir dir;
    auto band = [&](const std::string& out, const std::string& scene, std::vector<std::string> more, int width = kW) {
        render(renderArgs(scene, out, more, width), dir.path);
    };
    band("b0.exr", "showcase.json", {"--tile", "0/2"});
    band("b1.exr", "showcase.json", {"--tile", "1/2"});
    const std::string misfit = GetParam().name;
    if (misfit == "scene") band("x.exr", "shadow.json", {"--tile", "1/2"});
    if (misfit == "size") band("x.exr", "showcase.json", {"--tile", "1/2"}, 60);
    if (misfit == "method") band("x.exr", "showcase.json", {"--tile", "1/2", "--epsilon", "0.01"});
    if (misfit == "aovs") band("x.exr", "showcase.json", {"--tile", "1/2", "--aov", "depth"});
    if (misfit == "half") band("x.exr", "showcase.json", {"--tile", "1/2", "--exr-half"});
    if (misfit == "overlap") band("x.exr", "showcase.json", {"--region", "0,20," + std::to_string(kW) + ",30"});
    if (misfit == "png") band("x.png", "showcase.json", {"--tile", "1/2"});
    const auto before = std::distance(std::filesystem::directory_iterator(dir.path), {});
    std::vector<std::string> args = {"stitch"};
    args.insert(args.end(), GetParam().bands.begin(), GetParam().bands.end());
    if (std::find(args.begin(), args.end(), "-o") == args.end()) args.insert(args.end(), {"-o", "out.png"});
    CliResult r = runRaytrace(args, dir.path, kFixedDate);
    EXPECT_EQ(r.exitCode, 2) << r.err;
    EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(GetParam().message), std::string::npos) << r.err;
    EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path), {}), before) << "stitch wrote a file";
}

INSTANTIATE_TEST_SUITE_P(
    Misfits, CliStitchRefuses,
    ::testing::Values(
        Misfit{"scene", {"b0.exr", "x.exr"}, "x.exr: a band of another scene or other options"},
        Misfit{"size", {"b0.exr", "x.exr"}, "x.exr: a band of a 60x47 image, not 61x47"},
        Misfit{"method", {"b0.exr", "x.exr"}, "x.exr: a band of another scene or other options"},
        Misfit{"aovs", {"b0.exr", "x.exr"}, "x.exr: other AOVs than b0.exr"},
        Misfit{"half", {"b0.exr", "x.exr"}, "x.exr: channels stored as half floats"},
        Misfit{"missing", {"b1.exr"}, "the bands leave pixels 0,0,61,1 (x0,y0,x1,y1) of the 61x47 image uncovered"},
        Misfit{"twice", {"b0.exr", "b1.exr", "b1.exr"}, "b1.exr: overlaps b1.exr in 0,23,61,47"},
        Misfit{"overlap", {"b0.exr", "b1.exr", "x.exr"}, "x.exr: overlaps b0.exr in 0,20,61,23"},
        Misfit{"png", {"b0.exr", "x.png"}, "x.png: no raytrace:fingerprint attribute: not a band"},
        Misfit{"unreadable", {"b0.exr", "nothing.exr"}, "nothing.exr: cannot read"},
        Misfit{"output", {"b0.exr", "b1.exr", "-o", "./b1.exr"},
               "--output ./b1.exr is the band b1.exr; an output must not replace an input"}),
    [](const auto& testInfo) { return testInfo.param.name; });

}  // namespace
}  // namespace rt::test
