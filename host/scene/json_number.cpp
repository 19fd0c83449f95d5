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

double jsonNumberAsDouble(const JsonNumber& number) {
    return std::visit([](auto value) { return static_cast<double>(value); }, number);
}

}  // namespace rt
