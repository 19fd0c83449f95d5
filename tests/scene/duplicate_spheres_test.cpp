// findDuplicateSpheres against the plain definition, a map from each
// (center, radius) to the first entry that had it.
#include <array>
#include <cstdint>
#include <map>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "duplicate_spheres.h"

namespace rt {
namespace {

std::vector<DuplicateSphere> byDefinition(const std::vector<Sphere>& spheres, const std::vector<std::uint32_t>& entries) {
    std::map<std::array<float, 4>, std::uint32_t> first;
    std::vector<DuplicateSphere> duplicates;
    for (std::size_t i = 0; i < spheres.size(); ++i) {
        const Sphere& s = spheres[i];
        // float ==, so -0 is 0: the map's key is the value with its sign of zero dropped.
        const std::array<float, 4> key{s.center.x == 0 ? 0.0f : s.center.x, s.center.y == 0 ? 0.0f : s.center.y,
                                       s.center.z == 0 ? 0.0f : s.center.z, s.radius};
        const auto [at, isNew] = first.emplace(key, entries[i]);
        if (!isNew) duplicates.push_back({entries[i], at->second});
    }
    return duplicates;
}

// Spheres drawn from few values (many duplicates, -0 against 0) mixed with
// 300 000 distinct ones, enough that some distinct spheres share a 32-bit hash.
TEST(DuplicateSpheres, MatchTheDefinition) {
    std::mt19937 random(3);
    const float few[] = {0.0f, -0.0f, 1.0f, 2.5f};
    std::vector<Sphere> spheres;
    std::vector<std::uint32_t> entries;
    std::uniform_real_distribution<float> anywhere(-100.0f, 100.0f);
    for (std::uint32_t i = 0; i < 400000; ++i) {
        Sphere s;
        if (i % 4 == 0) {
            s.center = {few[random() % 4], few[random() % 4], few[random() % 4]};
            s.radius = few[2 + random() % 2];
        } else {
            s.center = {anywhere(random), anywhere(random), anywhere(random)};
            s.radius = 1.0f;
        }
        spheres.push_back(s);
        entries.push_back(2 * i + 1);  // entries skip the non-spheres between them
    }
    const std::vector<DuplicateSphere> expected = byDefinition(spheres, entries);
    const std::vector<DuplicateSphere> found = findDuplicateSpheres(spheres, entries);
    ASSERT_EQ(found.size(), expected.size());
    ASSERT_GT(expected.size(), 90000u);
    for (std::size_t i = 0; i < found.size(); ++i) {
        EXPECT_EQ(found[i].entry, expected[i].entry) << i;
        EXPECT_EQ(found[i].firstEntry, expected[i].firstEntry) << i;
    }
}

}  // namespace
}  // namespace rt
