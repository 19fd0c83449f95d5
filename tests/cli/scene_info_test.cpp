// Scene bounds from closed forms: sphere centre +- r; a tilted cylinder's box
// is the union of its end disks' boxes.
#include <cmath>

#include <gtest/gtest.h>

#include "scene_info.h"

namespace rt {
namespace {

TEST(SceneBounds, EmptySceneHasNoBounds) { EXPECT_TRUE(sceneBounds(Scene{}).empty()); }

TEST(SceneBounds, SphereAndTriangle) {
    Scene s;
    s.spheres.push_back({{1, 2, 3}, 0.5f, 0});
    s.triangles.push_back({{-4, 0, 0}, {0, 1, 7}, {1, 0, 0}, 0});
    Aabb b = sceneBounds(s);
    EXPECT_EQ(b.lo, vec3(-4, 0, 0));
    EXPECT_EQ(b.hi, vec3(1.5f, 2.5f, 7));
}

TEST(SceneBounds, CylinderTiltedAt45DegreesInXY) {
    // Axis (1,1,0)/sqrt2 from the origin to (2,2,0), radius 1: each end disk
    // reaches 1/sqrt2 along x and y (sqrt(1 - 1/2)) and 1 along z.
    Scene s;
    s.cylinders.push_back({{0, 0, 0}, {2, 2, 0}, 1.0f, true, 0});
    Aabb b = sceneBounds(s);
    const float e = std::sqrt(0.5f);
    EXPECT_NEAR(b.lo.x, -e, 1e-6);
    EXPECT_NEAR(b.lo.y, -e, 1e-6);
    EXPECT_NEAR(b.lo.z, -1.0f, 1e-6);
    EXPECT_NEAR(b.hi.x, 2 + e, 1e-6);
    EXPECT_NEAR(b.hi.y, 2 + e, 1e-6);
    EXPECT_NEAR(b.hi.z, 1.0f, 1e-6);
}

}  // namespace
}  // namespace rt
