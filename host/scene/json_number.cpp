#include "json_number.h"

#include <algorithm>
#include <bit>
#include <cfloat>
#include <charconv>
#include <cstdint>
#include <cmath>
#include <system_error>

namespace rt {

namespace {

// The tree keeps one double per number, and a float field reads it as
// float(double): rounded twice. That differs from rounding the text once
// only when the double lands exactly on the midpoint of two floats while
// the text lies beyond it (e.g. 1 + 2^-24 + 2^-60). There the double's
// neighbour on the text's side is kept instead, so the float is the
// correctly rounded one and the double still within one ulp of the text.
//
// Rounding twice can differ from once only where the double is such a
// midpoint: every midpoint of two floats is a double and rounding to nearest
// is monotonic, so elsewhere the text and its double lie between the same two
// midpoints and round to the same float. Only then is the text read again as
// a float (that second from_chars cost 5 % of a million-sphere load).
double keepFloatRoundingExact(double parsed, const char* first, const char* last) {
    const float nearest = static_cast<float>(parsed);
    if (static_cast<double>(nearest) == parsed) return parsed;
    // Between floats of the normal range a midpoint's double has its 29
    // fraction bits below the float's exactly 100...0: a test without nextafter.
    const auto bits = std::bit_cast<std::uint64_t>(parsed);
    if ((bits & 0x1FFFFFFFu) != 0x10000000u && std::fabs(parsed) >= FLT_MIN && std::fabs(parsed) <= FLT_MAX)
        return parsed;
    if (std::isfinite(nearest)) {
        const float beyond = std::nextafter(nearest, parsed > double(nearest) ? HUGE_VALF : -HUGE_VALF);
        if (std::isfinite(beyond) && (double(nearest) + double(beyond)) * 0.5 != parsed) return parsed;
    }
    float once = 0.0f;
    if (std::from_chars(first, last, once).ec != std::errc()) return parsed;  // outside float range
    if (static_cast<float>(parsed) == once) return parsed;
    return std::nextafter(parsed, static_cast<double>(once));
}

}  // namespace

bool isJsonNumber(std::string_view token) {
    std::size_t i = 0;
    auto digits = [&] {
        const std::size_t start = i;
        while (i < token.size() && token[i] >= '0' && token[i] <= '9') ++i;
        return i > start;
    };
    if (i < token.size() && token[i] == '-') ++i;
    if (i < token.size() && token[i] == '0') {
        ++i;
    } else if (!digits()) {
        return false;
    }
    if (i < token.size() && token[i] == '.' && (++i, !digits())) return false;
    if (i < token.size() && (token[i] == 'e' || token[i] == 'E')) {
        ++i;
        if (i < token.size() && (token[i] == '+' || token[i] == '-')) ++i;
        if (!digits()) return false;
    }
    return i == token.size();
}

std::optional<JsonNumber> readJsonNumber(std::string_view token) {
    const char* first = token.data();
    const char* last = token.data() + token.size();
    // A loop, not find_first_of(".eE"): that is three memchr calls per number.
    if (std::none_of(token.begin(), token.end(), [](char c) { return c == '.' || c == 'e' || c == 'E'; })) {
        std::int64_t signedValue = 0;
        if (std::from_chars(first, last, signedValue).ec == std::errc()) return signedValue;
        std::uint64_t unsignedValue = 0;
        if (std::from_chars(first, last, unsignedValue).ec == std::errc()) return unsignedValue;
    }
    double parsed = 0.0;
    if (std::from_chars(first, last, parsed).ec != std::errc()) return std::nullopt;
    return keepFloatRoundingExact(parsed, first, last);
}

std::optional<double> readJsonNumberAsDouble(std::string_view token) {
    // Clinger's fast path (1990): a decimal of at most 15 digits and at most
    // 22 after the point is m / 10^k with both exact doubles, and one IEEE
    // division rounds that correctly: from_chars's double, in one pass.
    static constexpr double kPowersOfTen[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                              1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                              1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
    constexpr int kMaxDigits = 15;
    const char* at = token.data();
    const char* const end = at + token.size();
    auto isDigit = [](char c) { return c >= '0' && c <= '9'; };
    const bool negative = at < end && *at == '-';
    at += negative;
    std::uint64_t mantissa = 0;
    int digits = 0, decimals = 0;
    if (at < end && *at == '0') {
        ++at;
    } else {
        for (; at < end && isDigit(*at); ++at, ++digits) mantissa = mantissa * 10 + std::uint64_t(*at - '0');
        if (digits == 0) return std::nullopt;  // no integer part: not a JSON number
    }
    const bool integer = at == end;
    if (at < end && *at == '.') {
        for (++at; at < end && isDigit(*at); ++at, ++digits, ++decimals)
            mantissa = mantissa * 10 + std::uint64_t(*at - '0');
    }
    if (at == end && digits <= kMaxDigits && (integer || decimals > 0)) {
        // An integer token stays an integer: "-0" reads as +0, as its int64 does.
        if (integer) return double(negative ? -std::int64_t(mantissa) : std::int64_t(mantissa));
        const double value = double(mantissa) / kPowersOfTen[decimals];
        return keepFloatRoundingExact(negative ? -value : value, token.data(), end);
    }
    if (!isJsonNumber(token)) return std::nullopt;  // the rest: an exponent, long, or not a number
    const std::optional<JsonNumber> number = readJsonNumber(token);
    if (!number) return std::nullopt;
    return jsonNumberAsDouble(*number);
}

double jsonNumberAsDouble(const JsonNumber& number) {
    return std::visit([](auto value) { return static_cast<double>(value); }, number);
}

}  // namespace rt
