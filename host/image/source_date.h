// The time images are stamped with. $SOURCE_DATE_EPOCH, the reproducible-builds
// convention (https://reproducible-builds.org/specs/source-date-epoch/), fixes
// it so that a render's files are byte-identical from run to run.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace rt {

constexpr const char* kSourceDateEpochVariable = "SOURCE_DATE_EPOCH";
// 9999-12-31 23:59:59 UTC: DateTime has four digits for the year (GCC's limit too).
constexpr int64_t kMaxSourceDateEpoch = 253402300799;

// $SOURCE_DATE_EPOCH as the convention defines it: a decimal whole number of
// seconds since 1970-01-01 00:00:00 UTC; nullopt when unset. Anything else
// (empty, not a whole number, negative, above kMaxSourceDateEpoch) is an
// InputError, never silently the current time.
std::optional<int64_t> sourceDateEpoch();

// EXIF / TIFF DateTime, "YYYY:MM:DD HH:MM:SS", of a time in UTC.
std::string exifDateTime(int64_t secondsSinceEpoch);

}  // namespace rt
