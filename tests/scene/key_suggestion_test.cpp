#include <array>

#include <gtest/gtest.h>

#include "key_suggestion.h"

namespace rt {
namespace {

constexpr std::array<std::string_view, 4> kSphereKeys{"type", "center", "radius", "material"};
constexpr std::array<std::string_view, 4> kCameraKeys{"eye", "look_at", "up", "fov_y_deg"};

TEST(ClosestMatch, SuggestsAKeyOneEditAway) {
    EXPECT_EQ(closestMatch("radus", kSphereKeys), "radius");   // deletion
    EXPECT_EQ(closestMatch("centre", kSphereKeys), "center");  // two substitutions
    EXPECT_EQ(closestMatch("typ", kSphereKeys), "type");
}

TEST(ClosestMatch, IgnoresCase) {
    EXPECT_EQ(closestMatch("Radius", kSphereKeys), "radius");
    EXPECT_EQ(closestMatch("lookAt", kCameraKeys), "look_at");  // A->_ plus inserted a
}

TEST(ClosestMatch, StaysQuietForUnrelatedWords) {
    EXPECT_FALSE(closestMatch("colour", kSphereKeys).has_value());
    EXPECT_FALSE(closestMatch("fov", kCameraKeys).has_value());  // 6 edits from fov_y_deg
    EXPECT_FALSE(closestMatch("xy", kCameraKeys).has_value());   // "up" is 2 edits: too many for a short word
}

}  // namespace
}  // namespace rt
