// "did you mean ...?" for misspelled keys and names.
#pragma once

#include <optional>
#include <span>
#include <string_view>

namespace rt {

// The candidate closest to word by case-insensitive Levenshtein distance, if it
// is close enough to be a plausible typo (1 edit for short words, up to 3 for
// long ones); ties go to the earlier candidate.
std::optional<std::string_view> closestMatch(std::string_view word, std::span<const std::string_view> candidates);

}  // namespace rt
