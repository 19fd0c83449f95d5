// The 8-bit sRGB encoding against IEC 61966-2-1 written out here: the
// reference formula, the table-driven encoder the image writer uses, and the
// colour file it fills from an image.
#include <bit>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "image.h"

namespace rt {
namespace {

int iecSrgb8(float linear) {
    double x = std::clamp(double(linear), 0.0, 1.0);
    double v = x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1.0 / 2.4) - 0.055;
    return int(std::floor(v * 255.0 + 0.5));
}

TEST(Srgb8, KnownLevels) {
    EXPECT_EQ(encodeSrgb8(0.0f), 0);
    EXPECT_EQ(encodeSrgb8(1.0f), 255);
    EXPECT_EQ(encodeSrgb8(2.0f), 255);
    EXPECT_EQ(encodeSrgb8(-1.0f), 0);
    EXPECT_EQ(encodeSrgb8(std::nanf("")), 0);
    EXPECT_EQ(encodeSrgb8(0.5f), 188);  // (1.055·0.5^(1/2.4) − 0.055)·255 = 187.52
    EXPECT_EQ(encodeSrgb8(0.0031308f * 0.5f), iecSrgb8(0.0031308f * 0.5f));  // linear segment
}

TEST(Srgb8, TableEncoderEqualsTheFormulaEverywhereThatMatters) {
    // Around every level boundary, then random values over [0, 1.1].
    for (int k = 0; k < 255; ++k) {
        double target = (k + 0.5) / 255.0;
        double linear = target <= 0.04045 ? target / 12.92 : std::pow((target + 0.055) / 1.055, 2.4);
        float x = float(linear);
        for (int step = 0; step < 8; ++step) {
            for (float y : {x, -x}) EXPECT_EQ(encodeSrgb8Fast(y), encodeSrgb8(y)) << y;
            x = std::nextafter(x, 0.0f);
        }
        x = float(linear);
        for (int step = 0; step < 8; ++step, x = std::nextafter(x, 2.0f))
            ASSERT_EQ(encodeSrgb8Fast(x), encodeSrgb8(x)) << x;
    }
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(0.0f, 1.1f);
    for (int i = 0; i < 200000; ++i) {
        float x = u(rng);
        ASSERT_EQ(encodeSrgb8Fast(x), encodeSrgb8(x)) << x;
        ASSERT_EQ(int(encodeSrgb8(x)), iecSrgb8(x)) << x;
    }
    EXPECT_EQ(encodeSrgb8Fast(std::nanf("")), 0);
    EXPECT_EQ(encodeSrgb8Fast(INFINITY), 255);
}

// The table encoder indexes buckets by the top 17 bits of the float: check
// the first and last float of every bucket below 1.0, where a wrong bucket
// level or a missed threshold would show.
TEST(Srgb8, TableEncoderEqualsTheFormulaAtEveryBucketEdge) {
    for (uint32_t bucket = 0; bucket < (0x3F800000u >> 15); ++bucket) {
        for (uint32_t bits : {bucket << 15, ((bucket + 1) << 15) - 1}) {
            float x = std::bit_cast<float>(bits);
            ASSERT_EQ(encodeSrgb8Fast(x), encodeSrgb8(x)) << x << " (bits " << bits << ")";
        }
    }
}

// The colour file of an 8-bit format holds the levels of the image's RGB,
// the alpha dropped, in pixel order: checked against the IEC formula pixel by
// pixel on an image large enough to be converted on several threads, with
// values that vary along every row and column and cover (-inf, +inf) and NaN.
TEST(Srgb8, ColourFileHoldsEveryPixelsLevels) {
    Image image;
    image.width = 1531;  // odd sizes: no range boundary falls on a row's start
    image.height = 743;
    image.rgba.resize(size_t(image.width) * image.height * 4);
    std::mt19937 random(7);
    std::uniform_real_distribution<float> level(-0.1f, 1.1f);
    for (float& v : image.rgba) v = level(random);
    image.rgba[5] = std::nanf("");
    image.rgba[10] = -INFINITY;
    image.rgba[image.rgba.size() - 2] = INFINITY;
    for (const char* name : {"x.png", "x.jpg", "x.tif", "x.ppm"}) {
        const ImageFile file = colorFile(name, image, WriteOptions{});
        ASSERT_EQ(file.channels, (std::vector<std::string>{"R", "G", "B"})) << name;
        ASSERT_EQ(file.storage, std::vector<Storage>(3, Storage::Srgb8)) << name;
        EXPECT_TRUE(file.values.empty()) << name;
        ASSERT_EQ(file.srgb8.size(), size_t(image.width) * image.height * 3) << name;
        for (size_t i = 0; i < size_t(image.width) * image.height; ++i)
            for (size_t c = 0; c < 3; ++c) {
                const float x = image.rgba[i * 4 + c];
                const int expected = std::isnan(x) ? 0 : iecSrgb8(x);
                ASSERT_EQ(int(file.srgb8[i * 3 + c]), expected) << name << " pixel " << i << " channel " << c;
            }
    }
    // Float formats keep the linear values themselves.
    const ImageFile exr = colorFile("x.exr", image, WriteOptions{});
    EXPECT_TRUE(exr.srgb8.empty());
    ASSERT_EQ(exr.values.size(), size_t(image.width) * image.height * 3);
    for (size_t i = 0; i < size_t(image.width) * image.height; ++i)
        for (size_t c = 0; c < 3; ++c)
            ASSERT_TRUE(std::bit_cast<uint32_t>(exr.values[i * 3 + c]) == std::bit_cast<uint32_t>(image.rgba[i * 4 + c]))
                << "pixel " << i << " channel " << c;
}

}  // namespace
}  // namespace rt
