// A scene's float is its number's text correctly rounded to a float, once,
// although the reader keeps a double in between (json_number.h). The oracle
// is std::from_chars into a float, which rounds the text once.
#include <bit>
#include <charconv>
#include <cmath>
#include <cfloat>
#include <cstdio>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "json_number.h"

namespace rt {
namespace {

// The float a float field reads: float(double), after the reader's choice of double.
float asFieldReadsIt(const std::string& token) {
    EXPECT_TRUE(isJsonNumber(token)) << token;
    const auto number = readJsonNumber(token);
    EXPECT_TRUE(number) << token;
    return static_cast<float>(jsonNumberAsDouble(number.value_or(0.0)));
}

float roundedOnce(const std::string& token) {
    float once = 0.0f;
    EXPECT_EQ(std::from_chars(token.data(), token.data() + token.size(), once).ec, std::errc()) << token;
    return once;
}

// Texts on and around the midpoints of random floats (the only places where
// rounding twice can differ), in 8 to 40 significant digits, so the texts lie
// on both sides of each midpoint and on it; subnormals and the top of the range too.
TEST(JsonNumber, FloatsAreTheTextRoundedOnce) {
    std::mt19937 random(7);
    std::uniform_int_distribution<std::uint32_t> bits(0, 0x7F7FFFFE);  // finite positive floats below FLT_MAX
    int checked = 0;
    for (int i = 0; i < 20000; ++i) {
        float low = std::bit_cast<float>(bits(random));
        if (i % 10 == 0) low = std::bit_cast<float>(bits(random) % 0x00800000);  // subnormal
        if (i == 1) low = std::nextafter(FLT_MAX, 0.0f);
        const float high = std::nextafter(low, HUGE_VALF);
        const double midpoint = (double(low) + double(high)) * 0.5;
        for (int digits = 8; digits <= 40; digits += 4) {
            char token[80];
            std::snprintf(token, sizeof token, "%.*e", digits - 1, (i & 1) ? -midpoint : midpoint);
            EXPECT_EQ(asFieldReadsIt(token), roundedOnce(token)) << token;
            ++checked;
        }
    }
    EXPECT_EQ(checked, 20000 * 9);
}

}  // namespace
}  // namespace rt
