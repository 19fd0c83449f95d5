// The host's zero-area verdict, which the kernel's watertight test trusts
// instead of computing the edge cross product itself: exactly collinear and
// repeated vertices in both precisions, and a tiny triangle whose float32
// cross product underflows to zero while the float64 one does not.
#include <gtest/gtest.h>

#include "zero_area.h"

namespace rt {
namespace {

Triangle triangle(vec3 a, vec3 b, vec3 c) {
    Triangle t;
    t.v0 = a;
    t.v1 = b;
    t.v2 = c;
    return t;
}

TEST(ZeroArea, CollinearAndRepeatedVerticesInBothPrecisions) {
    for (const Triangle& t : {triangle({0, 0, 0}, {1, 1, 0}, {2, 2, 0}), triangle({1, 2, 3}, {1, 2, 3}, {4, 5, 6}),
                              triangle({5, 5, 5}, {5, 5, 5}, {5, 5, 5}), triangle({-3, 0, 7}, {0, 0, 7}, {9, 0, 7})}) {
        EXPECT_TRUE(zeroAreaInFloat32(t));
        EXPECT_TRUE(zeroAreaInFloat64(t));
    }
}

TEST(ZeroArea, OrdinaryAndNeedleTrianglesHaveArea) {
    EXPECT_FALSE(zeroAreaInFloat32(triangle({0, 0, 0}, {1, 0, 0}, {0, 1, 0})));
    EXPECT_FALSE(zeroAreaInFloat64(triangle({0, 0, 0}, {1, 0, 0}, {0, 1, 0})));
    // A needle: 1e-6 wide and 1 long, far from underflow.
    EXPECT_FALSE(zeroAreaInFloat32(triangle({0, 0, 0}, {1, 0, 0}, {0.5f, 1e-6f, 0})));
    EXPECT_FALSE(zeroAreaInFloat64(triangle({0, 0, 0}, {1, 0, 0}, {0.5f, 1e-6f, 0})));
}

TEST(ZeroArea, UnderflowIsZeroOnlyWhereTheArithmeticSaysSo) {
    // Edges of 1e-23: their products (1e-46) flush below float's smallest
    // subnormal (1.4e-45) to 0, while double holds them.
    const Triangle tiny = triangle({0, 0, 0}, {1e-23f, 0, 0}, {0, 1e-23f, 0});
    EXPECT_TRUE(zeroAreaInFloat32(tiny));
    EXPECT_FALSE(zeroAreaInFloat64(tiny));
}

}  // namespace
}  // namespace rt
