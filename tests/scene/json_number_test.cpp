// A scene's float is its number's text correctly rounded to a float, once,
// although the reader keeps a double in between (json_number.h). The oracle
// is std::from_chars into a float, which rounds the text once.
#include <bit>
#include <charconv>
#include <cmath>
#include <cfloat>
#include <cstdio>
#include <optional>
#include <random>
#include <string>
#include <vector>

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

// The one-pass reader against the two passes it stands for (isJsonNumber,
// then readJsonNumber): the same double to the bit, or both refuse; and its
// floats, like theirs, are the text rounded once.
std::optional<double> twoPasses(const std::string& token) {
    if (!isJsonNumber(token)) return std::nullopt;
    const auto number = readJsonNumber(token);
    if (!number) return std::nullopt;
    return jsonNumberAsDouble(*number);
}

TEST(JsonNumber, OnePassReadsWhatTwoPassesRead) {
    std::vector<std::string> tokens = {"0", "-0", "0.0", "-0.0", "1", "-1", "0.5", "10", "100.25", "01", "1.", ".5",
                                       "-", "", "+1", "1e", "1e5", "1.5E-3", "00.1", "0.", "-.5", "1.5.2", "1x",
                                       "123456789012345", "1234567890123456", "0.123456789012345",
                                       "0.1234567890123456", "9007199254740993", "999999999999999.9",
                                       "0.0000000000000000000001", "0.00000000000000000000001", "3.4028235e38",
                                       "340282356779733661637539395458142568448", "1.401298464324817e-45"};
    std::mt19937 random(11);
    std::uniform_real_distribution<double> wide(-1e6, 1e6);
    std::uniform_int_distribution<std::uint32_t> bits(0, 0x7F7FFFFE);
    for (int i = 0; i < 40000; ++i) {
        char token[96];
        const int decimals = i % 23;
        std::snprintf(token, sizeof token, "%.*f", decimals, wide(random) / std::pow(10.0, i % 7));
        tokens.push_back(token);
        // Around float midpoints, in fixed notation of 15 significant digits or fewer.
        const float low = std::bit_cast<float>(bits(random) % 0x4B000000 + 0x3C000000);  // about 2^-7 .. 2^23
        const double midpoint = (double(low) + double(std::nextafter(low, HUGE_VALF))) * 0.5;
        std::snprintf(token, sizeof token, "%.*g", 9 + i % 7, midpoint);
        tokens.push_back(token);
        tokens.push_back(std::to_string(std::int64_t(wide(random)) * (1 + i % 1000)));
    }
    int fast = 0;
    for (const std::string& token : tokens) {
        const std::optional<double> expected = twoPasses(token), got = readJsonNumberAsDouble(token);
        ASSERT_EQ(bool(expected), bool(got)) << token;
        if (!expected) continue;
        EXPECT_EQ(std::bit_cast<std::uint64_t>(*expected), std::bit_cast<std::uint64_t>(*got)) << token;
        // An integer token is read as an integer, so "-0" is +0 (a float reading gives -0).
        const bool integerZero = *got == 0.0 && token.find_first_of(".eE") == std::string::npos;
        float once = 0.0f;
        if (!integerZero && std::from_chars(token.data(), token.data() + token.size(), once).ec == std::errc() &&
            std::isfinite(once))
            EXPECT_EQ(std::bit_cast<std::uint32_t>(static_cast<float>(*got)), std::bit_cast<std::uint32_t>(once)) << token;
        fast += token.find_first_of("eE") == std::string::npos && token.size() <= 16;
    }
    EXPECT_GT(fast, 60000);  // most tokens take the one-pass branch
}

}  // namespace
}  // namespace rt
