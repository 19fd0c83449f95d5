// --aov depth,normal,albedo checked against closed-form geometry: a sphere of
// radius r at distance D straight ahead of the eye. For a pixel's unit ray d
// from the eye at the origin, t = d.c - sqrt((d.c)^2 - |c|^2 + r^2) is the
// distance to the near hit, n = (t d - c) / r the outward (eye-facing) normal.
#include <cmath>
#include <optional>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>
#include <gtest/gtest.h>

#include "cli_runner.h"

namespace rt::test {
namespace {

constexpr int kSize = 33;  // odd: the centre pixel's ray is the view axis
constexpr double kRadius = 1.0, kDistance = 5.0, kFovDeg = 30.0;
const glm::dvec3 kKd(0.25, 0.5, 0.75);  // exact in float32

const char* kScene = R"({"camera": {"eye": [0, 0, 0], "look_at": [0, 0, 1], "fov_y_deg": 30},
  "render": {"width": 33, "height": 33, "background": [0.3, 0.3, 0.3]},
  "lights": [{"type": "point", "position": [2, 3, -1]}],
  "materials": {"m": {"kd": [0.25, 0.5, 0.75], "ks": [0.5, 0.5, 0.5], "reflectivity": 0.5}},
  "objects": [{"type": "sphere", "center": [0, 0, 5], "radius": 1, "material": "m"}]})";

glm::dvec3 pixelRay(int i, int j) {
    const double tanHalf = std::tan(kFovDeg * 0.5 * M_PI / 180.0);
    // forward +z, right = forward x up = -x, up' = +y; square image
    return glm::normalize(glm::dvec3(-(2.0 * (i + 0.5) / kSize - 1.0) * tanHalf,
                                     (1.0 - 2.0 * (j + 0.5) / kSize) * tanHalf, 1.0));
}

std::optional<double> hitDistance(const glm::dvec3& d) {
    const glm::dvec3 c(0, 0, kDistance);
    double b = glm::dot(d, c), disc = b * b - glm::dot(c, c) + kRadius * kRadius;
    if (disc < 1e-3) return std::nullopt;  // misses, or too close to the silhouette to judge
    return b - std::sqrt(disc);
}

struct Pass {
    const ReadImage& img;
    std::string depth, nx, ny, nz, ar, ag, ab;
};

void expectSphereAovs(const Pass& p) {
    // Centre pixel: depth D - r, normal towards the eye, albedo kd.
    const int mid = kSize / 2;
    EXPECT_NEAR(p.img.at(mid, mid, p.depth), kDistance - kRadius, 1e-4);
    EXPECT_NEAR(p.img.at(mid, mid, p.nz), -1.0, 1e-6);
    // Every pixel against the closed form; background pixels all zero.
    int hits = 0, misses = 0;
    for (int j = 0; j < kSize; ++j)
        for (int i = 0; i < kSize; ++i) {
            glm::dvec3 d = pixelRay(i, j);
            std::optional<double> t = hitDistance(d);
            const glm::dvec3 c(0, 0, kDistance);
            if (t) {
                ++hits;
                glm::dvec3 n = (*t * d - c) / kRadius;
                EXPECT_NEAR(p.img.at(i, j, p.depth), *t, 1e-4) << i << "," << j;
                EXPECT_NEAR(p.img.at(i, j, p.nx), n.x, 1e-4) << i << "," << j;
                EXPECT_NEAR(p.img.at(i, j, p.ny), n.y, 1e-4) << i << "," << j;
                EXPECT_NEAR(p.img.at(i, j, p.nz), n.z, 1e-4) << i << "," << j;
                EXPECT_EQ(p.img.at(i, j, p.ar), kKd.r);
                EXPECT_EQ(p.img.at(i, j, p.ag), kKd.g);
                EXPECT_EQ(p.img.at(i, j, p.ab), kKd.b);
            } else if (glm::length(glm::cross(c, d)) > kRadius * 1.01) {
                ++misses;
                for (const std::string* ch : {&p.depth, &p.nx, &p.ny, &p.nz, &p.ar, &p.ag, &p.ab})
                    EXPECT_EQ(p.img.at(i, j, *ch), 0.0f) << *ch << " at " << i << "," << j;
            }
        }
    EXPECT_GT(hits, 100);
    EXPECT_GT(misses, 100);
}

TEST(CliAov, ExrCarriesFloat32AovChannelsBesideHalfColour) {
    TempDir dir;
    writeText(dir.path / "scene.json", kScene);
    CliResult r = runRaytrace({"render", "scene.json", "-o", "out.exr", "-q", "--exr-half", "--aov",
                               "depth,normal,albedo"}, dir.path);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    ReadImage img = readImage(dir.path / "out.exr");
    for (const char* ch : {"R", "G", "B"}) EXPECT_EQ(img.formats[size_t(img.channel(ch))], "half") << ch;
    for (const char* ch : {"Z", "N.X", "N.Y", "N.Z", "albedo.R", "albedo.G", "albedo.B"}) {
        ASSERT_GE(img.channel(ch), 0) << ch;
        EXPECT_EQ(img.formats[size_t(img.channel(ch))], "float") << ch;
    }
    expectSphereAovs({img, "Z", "N.X", "N.Y", "N.Z", "albedo.R", "albedo.G", "albedo.B"});
}

TEST(CliAov, EightBitOutputGetsSidecarExrFiles) {
    TempDir dir;
    writeText(dir.path / "scene.json", kScene);
    CliResult r = runRaytrace({"render", "scene.json", "-o", "out.png", "-q", "--aov", "albedo,depth,normal"},
                              dir.path);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    ReadImage depth = readImage(dir.path / "out.depth.exr");
    ReadImage normal = readImage(dir.path / "out.normal.exr");
    ReadImage albedo = readImage(dir.path / "out.albedo.exr");
    EXPECT_EQ(depth.channels, (std::vector<std::string>{"Z"}));
    EXPECT_EQ(normal.channels, (std::vector<std::string>{"X", "Y", "Z"}));
    EXPECT_EQ(albedo.channels, (std::vector<std::string>{"R", "G", "B"}));
    for (const ReadImage* img : {&depth, &normal, &albedo}) {
        EXPECT_EQ(img->width, kSize);
        for (const std::string& f : img->formats) EXPECT_EQ(f, "float");
    }
    // One image holding all three, so the same per-pixel checks apply.
    ReadImage all = depth;
    all.channels = {"Z", "X", "Y", "NZ", "R", "G", "B"};
    all.values.clear();
    for (size_t i = 0; i < size_t(kSize * kSize); ++i) {
        all.values.push_back(depth.values[i]);
        for (int c = 0; c < 3; ++c) all.values.push_back(normal.values[i * 3 + size_t(c)]);
        for (int c = 0; c < 3; ++c) all.values.push_back(albedo.values[i * 3 + size_t(c)]);
    }
    expectSphereAovs({all, "Z", "X", "Y", "NZ", "R", "G", "B"});
}

TEST(CliAov, OnlyTheRequestedSidecarsAreWritten) {
    TempDir dir;
    writeText(dir.path / "scene.json", kScene);
    ASSERT_EQ(runRaytrace({"render", "scene.json", "-o", "out.png", "-q", "--aov", "depth"}, dir.path).exitCode, 0);
    EXPECT_TRUE(std::filesystem::exists(dir.path / "out.depth.exr"));
    EXPECT_FALSE(std::filesystem::exists(dir.path / "out.normal.exr"));
    EXPECT_FALSE(std::filesystem::exists(dir.path / "out.albedo.exr"));
}

TEST(CliAov, UnwritableSidecarStopsTheRenderBeforeAnyFileIsWritten) {
    TempDir dir;
    writeText(dir.path / "scene.json", kScene);
    std::filesystem::create_directory(dir.path / "out.normal.exr");
    CliResult r = runRaytrace({"render", "scene.json", "-o", "out.png", "--aov", "depth,normal"}, dir.path);
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("out.normal.exr: is a directory"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir.path / "out.png"));
    EXPECT_FALSE(std::filesystem::exists(dir.path / "out.depth.exr"));
}

TEST(CliAov, UnknownAovIsAUsageError) {
    TempDir dir;
    writeText(dir.path / "scene.json", kScene);
    CliResult r = runRaytrace({"render", "scene.json", "-o", "out.png", "--aov", "depth,motion"}, dir.path);
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir.path / "out.png"));
}

}  // namespace
}  // namespace rt::test
