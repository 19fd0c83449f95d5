#include "source_date.h"

#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string_view>

#include "error.h"

namespace rt {
namespace {

std::optional<int64_t> parseSourceDateEpoch(const char* value) {
    if (value == nullptr) return std::nullopt;
    const std::string_view text(value);
    int64_t seconds = 0;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), seconds);
    if (text.empty() || error != std::errc() || end != text.data() + text.size() || seconds < 0 ||
        seconds > kMaxSourceDateEpoch) {
        throw InputError(std::string("$") + kSourceDateEpochVariable + " is \"" + std::string(text) +
                         "\"; expected a whole number of seconds since 1970-01-01 UTC from 0 to " +
                         std::to_string(kMaxSourceDateEpoch));
    }
    return seconds;
}

}  // namespace

std::optional<int64_t> sourceDateEpoch() { return parseSourceDateEpoch(std::getenv(kSourceDateEpochVariable)); }

std::string exifDateTime(int64_t secondsSinceEpoch) {
    const std::time_t t = std::time_t(secondsSinceEpoch);
    std::tm utc{};
    gmtime_r(&t, &utc);
    char text[80];  // room for any int fields, though a valid epoch gives 19 characters
    std::snprintf(text, sizeof text, "%04d:%02d:%02d %02d:%02d:%02d", utc.tm_year + 1900, utc.tm_mon + 1,
                  utc.tm_mday, utc.tm_hour, utc.tm_min, utc.tm_sec);
    return text;
}

}  // namespace rt
