// A JSON number token -> the value a scene reads from it. One home for the
// rounding rules, shared by the tree builder and the objects' fast path, so
// both read every number to the same bits.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>
#include <variant>

namespace rt {

// RFC 8259 section 6: -? (0 | [1-9][0-9]*) (. [0-9]+)? ([eE] [+-]? [0-9]+)?
bool isJsonNumber(std::string_view token);

// An integer token stays an integer (messages print it as written); one too
// large for 64 bits becomes a double.
using JsonNumber = std::variant<std::int64_t, std::uint64_t, double>;

// The value of a token isJsonNumber accepts, read with std::from_chars
// (correctly rounded, Clinger 1990 / Lemire's fast_float in libstdc++);
// nullopt when it lies outside a double's range (it overflows, or a nonzero
// value underflows to 0). A double is chosen so that float(it) is the token
// correctly rounded to a float (see keepFloatRoundingExact in the .cpp).
std::optional<JsonNumber> readJsonNumber(std::string_view token);

// What a float field reads from the number: float(double(value)).
double jsonNumberAsDouble(const JsonNumber& number);

// jsonNumberAsDouble(readJsonNumber(token)) where isJsonNumber(token), else
// nullopt (as for a number out of range): the same bits, in one pass for a
// short decimal without exponent, the numbers scene files are mostly made of.
std::optional<double> readJsonNumberAsDouble(std::string_view token);

}  // namespace rt
