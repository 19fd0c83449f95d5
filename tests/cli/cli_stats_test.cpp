// --stats / --stats-json ray counts through the real CLI, for scenes where the
// counts follow from geometry: every pixel casts one primary ray; with the
// light at the eye every visible point faces the light unoccluded, so each
// pixel that hits traces exactly one shadow feeler; a mirror's reflected ray
// leaves the convex sphere and escapes, so it adds one reflection ray per hit.
#include <cmath>
#include <fstream>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.h"

namespace rt::test {
namespace {

constexpr int kW = 40, kH = 30;
constexpr double kFovDeg = 40.0;

std::string sphereScene(double radius, double reflectivity, int maxDepth) {
    return R"({"camera": {"eye": [0, 0, 0], "look_at": [0, 0, 1], "fov_y_deg": 40},
  "render": {"width": 40, "height": 30, "max_depth": )" + std::to_string(maxDepth) + R"(},
  "lights": [{"type": "point", "position": [0, 0, 0], "intensity": [1, 1, 1]}],
  "materials": {"m": {"kd": [0.5, 0.5, 0.5], "reflectivity": )" + std::to_string(reflectivity) + R"(}},
  "objects": [{"type": "sphere", "center": [0, 0, 10], "radius": )" + std::to_string(radius) + R"(, "material": "m"}]})";
}

nlohmann::json renderStats(const TempDir& dir, const std::string& scene) {
    writeText(dir.path / "scene.json", scene);
    CliResult r = runRaytrace({"render", "scene.json", "-o", "out.png", "--quiet", "--stats-json", "stats.json"},
                              dir.path);
    EXPECT_EQ(r.exitCode, 0) << r.err;
    return nlohmann::json::parse(std::ifstream(dir.path / "stats.json"));
}

// Pixels whose primary ray (the scene format's camera, eye at the origin
// looking down +z) passes the sphere's centre closer than `radius`, counted
// apart from those within a relative band of the silhouette where float32
// rounding may go either way.
struct HitCount {
    int sure = 0, ambiguous = 0;
};
HitCount spherePixels(double radius) {
    HitCount c;
    const double tanHalf = std::tan(kFovDeg * 0.5 * M_PI / 180.0), aspect = double(kW) / kH;
    const glm::dvec3 center(0, 0, 10);
    for (int j = 0; j < kH; ++j)
        for (int i = 0; i < kW; ++i) {
            // forward +z, right = forward x up = -x, up' = +y
            glm::dvec3 dir = glm::normalize(glm::dvec3(-(2.0 * (i + 0.5) / kW - 1.0) * tanHalf * aspect,
                                                       (1.0 - 2.0 * (j + 0.5) / kH) * tanHalf, 1.0));
            double missDistance = glm::length(glm::cross(center, dir));
            if (std::abs(missDistance - radius) < 1e-4 * radius) ++c.ambiguous;
            else if (missDistance < radius) ++c.sure;
        }
    return c;
}

TEST(CliStats, SphereFillingTheViewCastsOneShadowRayPerPixel) {
    // Radius 9 at distance 10 spans asin(0.9) = 64 deg; the view's corners are 31 deg off axis.
    TempDir dir;
    nlohmann::json s = renderStats(dir, sphereScene(9.0, 0.0, 0));
    EXPECT_EQ(s["rays"]["primary"], kW * kH);
    EXPECT_EQ(s["rays"]["shadow"], kW * kH);
    EXPECT_EQ(s["rays"]["reflection"], 0);
    EXPECT_EQ(s["rays"]["total"], 2 * kW * kH);
}

TEST(CliStats, MirrorSphereAddsOneEscapingReflectionRayPerPixel) {
    TempDir dir;
    nlohmann::json s = renderStats(dir, sphereScene(9.0, 0.5, 3));
    EXPECT_EQ(s["rays"]["primary"], kW * kH);
    EXPECT_EQ(s["rays"]["shadow"], kW * kH);
    EXPECT_EQ(s["rays"]["reflection"], kW * kH);
}

TEST(CliStats, PartlyCoveredViewCountsShadowRaysOfHitPixelsOnly) {
    TempDir dir;
    const double radius = 2.0;
    HitCount expected = spherePixels(radius);
    ASSERT_GT(expected.sure, 50);
    ASSERT_LT(expected.sure + expected.ambiguous, kW * kH - 50);
    nlohmann::json s = renderStats(dir, sphereScene(radius, 0.0, 0));
    EXPECT_EQ(s["rays"]["primary"], kW * kH);
    EXPECT_GE(s["rays"]["shadow"].get<int>(), expected.sure);
    EXPECT_LE(s["rays"]["shadow"].get<int>(), expected.sure + expected.ambiguous);
}

TEST(CliStats, TextReportNamesSizeDeviceSpecializationRaysAndPhases) {
    TempDir dir;
    writeText(dir.path / "scene.json", sphereScene(9.0, 0.0, 0));
    CliResult r = runRaytrace({"render", "scene.json", "-o", "out.png", "--quiet", "--stats"}, dir.path);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("40x30"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("device         " + defaultDevice().name + " (" + defaultDevice().type + ", "), std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find("spheres=1"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("primary 1200, shadow 1200, reflection 0, refraction 0, total 2400"), std::string::npos) << r.out;
    for (const char* phase : {"load", "pipeline", "render", "readback", "write"})
        EXPECT_NE(r.out.find(phase), std::string::npos) << phase;
    EXPECT_NE(r.out.find("Mrays/s"), std::string::npos);
    EXPECT_TRUE(r.err.empty()) << "--quiet printed: " << r.err;
}

// The kernel cache through the CLI: a first render stores the specialized
// kernel, the next reads it back, a damaged file is made again, and a cache
// that cannot be written costs only the store; every image has the pixels
// of the render that uses no cache.
TEST(CliStats, KernelSourceSaysWhereTheKernelCameFromAndThePixelsNeverDepend) {
    TempDir dir;
    const std::string scene = (scenesDir() / "showcase.json").string();
    auto render = [&](const std::string& env, const std::string& out) {
        CliResult r = runRaytrace({"render", scene, "--width", "48", "--height", "27", "-o", out, "--quiet",
                                   "--stats-json", out + ".json"},
                                  dir.path, env);
        EXPECT_EQ(r.exitCode, 0) << r.err;
        EXPECT_TRUE(r.err.empty()) << r.err;
        return nlohmann::json::parse(std::ifstream(dir.path / (out + ".json")))["kernel_source"].get<std::string>();
    };
    const std::string cache = "RAYTRACE_CACHE_DIR=" + shellQuote((dir.path / "cache").string()) + " ";
    EXPECT_EQ(render("RAYTRACE_CACHE_DISABLE=1 ", "none.png"), "made");
    EXPECT_FALSE(std::filesystem::exists(dir.path / "cache"));
    EXPECT_EQ(render(cache, "first.png"), "stored");
    std::vector<std::filesystem::path> files;
    for (const auto& e : std::filesystem::directory_iterator(dir.path / "cache")) files.push_back(e.path());
    ASSERT_EQ(files.size(), 1u);
    EXPECT_EQ(render(cache, "second.png"), "cached");
    std::filesystem::resize_file(files[0], std::filesystem::file_size(files[0]) / 2);
    EXPECT_EQ(render(cache, "damaged.png"), "stored");
    EXPECT_EQ(render(cache, "again.png"), "cached");
    writeText(dir.path / "not-a-folder", "x");
    EXPECT_EQ(render("RAYTRACE_CACHE_DIR=" + shellQuote((dir.path / "not-a-folder").string()) + " ", "unwritable.png"),
              "not_stored");
    const ReadImage expected = readImage(dir.path / "none.png");
    ASSERT_EQ(expected.values.size(), size_t(48 * 27 * 3));
    for (const char* name : {"first.png", "second.png", "damaged.png", "again.png", "unwritable.png"})
        EXPECT_EQ(readImage(dir.path / name).values, expected.values) << name;
}

}  // namespace
}  // namespace rt::test
