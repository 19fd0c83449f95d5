// Ray/triangle routines, run on the device through the test kernel.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "gpu_test_env.h"

namespace rt::test {
namespace {

struct Variant {
    uint32_t method;
    Precision precision;
};

const glm::vec3 kV0{0, 0, 0}, kV1{1, 0, 0}, kV2{0, 1, 0};  // in the plane z = 0

class TriangleTest : public ::testing::TestWithParam<Variant> {
protected:
    gpu::TestResult run(glm::vec3 origin, glm::vec3 dir, glm::vec3 v0 = kV0, glm::vec3 v1 = kV1,
                        glm::vec3 v2 = kV2) {
        return runQueries({triangleQuery(origin, dir, v0, v1, v2, GetParam().method)}, GetParam().precision)[0];
    }
};

TEST_P(TriangleTest, HitGivesDistanceAndBarycentrics) {
    gpu::TestResult r = run({0.25f, 0.5f, -2}, {0, 0, 1});
    ASSERT_TRUE(isHit(r));
    EXPECT_NEAR(r.hit.x, 2.0f, 1e-6f);
    EXPECT_NEAR(r.hit.y, 0.25f, 1e-6f);  // weight of v1 = x
    EXPECT_NEAR(r.hit.z, 0.5f, 1e-6f);   // weight of v2 = y
    EXPECT_NEAR(std::abs(r.normal.z), 1.0f, 1e-6f);
}

TEST_P(TriangleTest, ObliqueRayHitsAtTheParametricDistance) {
    // From (0.2, 0.2, 3) towards the point (0.3, 0.1, 0): t = 1 for that direction.
    gpu::TestResult r = run({0.2f, 0.2f, 3}, {0.1f, -0.1f, -3});
    ASSERT_TRUE(isHit(r));
    EXPECT_NEAR(r.hit.x, 1.0f, 1e-5f);
    EXPECT_NEAR(r.hit.y, 0.3f, 1e-5f);
    EXPECT_NEAR(r.hit.z, 0.1f, 1e-5f);
}

TEST_P(TriangleTest, BothSidesAreHit) {
    EXPECT_TRUE(isHit(run({0.2f, 0.2f, 1}, {0, 0, -1})));
    EXPECT_TRUE(isHit(run({0.2f, 0.2f, -1}, {0, 0, 1})));
}

TEST_P(TriangleTest, JustOutsideEachEdgeMisses) {
    EXPECT_FALSE(isHit(run({0.5f, -0.001f, -1}, {0, 0, 1})));   // below v0-v1
    EXPECT_FALSE(isHit(run({-0.001f, 0.5f, -1}, {0, 0, 1})));   // left of v0-v2
    EXPECT_FALSE(isHit(run({0.501f, 0.501f, -1}, {0, 0, 1})));  // beyond v1-v2
}

TEST_P(TriangleTest, RaysParallelToThePlaneMiss) {
    EXPECT_FALSE(isHit(run({-1, 0.25f, 0}, {1, 0, 0})));   // in the plane
    EXPECT_FALSE(isHit(run({-1, 0.25f, 0.1f}, {1, 0, 0})));  // above it
}

TEST_P(TriangleTest, TriangleBehindTheRayMisses) {
    EXPECT_FALSE(isHit(run({0.2f, 0.2f, 1}, {0, 0, 1})));
}

TEST_P(TriangleTest, DegenerateTrianglesNeverHit) {
    // Collinear vertices and a point triangle, hit dead on.
    EXPECT_FALSE(isHit(run({0.5f, 0.5f, -1}, {0, 0, 1}, {0, 0, 0}, {1, 1, 0}, {2, 2, 0})));
    EXPECT_FALSE(isHit(run({0, 0, -1}, {0, 0, 1}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0})));
    EXPECT_FALSE(isHit(run({-1, -1, 0}, {1, 1, 0}, {0, 0, 0}, {1, 1, 0}, {2, 2, 0})));
}

TEST_P(TriangleTest, NaNRayNeverHits) {
    EXPECT_FALSE(isHit(run({std::nanf(""), 0.2f, -1}, {0, 0, 1})));
    EXPECT_FALSE(isHit(run({0.2f, 0.2f, -1}, {0, std::nanf(""), 1})));
}

std::string methodName(uint32_t m) {
    return m == RT_TRIANGLE_CRAMER ? "cramer" : m == RT_TRIANGLE_MOLLER_TRUMBORE ? "moller_trumbore" : "watertight";
}

INSTANTIATE_TEST_SUITE_P(
    Methods, TriangleTest,
    ::testing::Values(Variant{RT_TRIANGLE_CRAMER, Precision::Float32},
                      Variant{RT_TRIANGLE_MOLLER_TRUMBORE, Precision::Float32},
                      Variant{RT_TRIANGLE_WATERTIGHT, Precision::Float32},
                      Variant{RT_TRIANGLE_CRAMER, Precision::Float64},
                      Variant{RT_TRIANGLE_MOLLER_TRUMBORE, Precision::Float64},
                      Variant{RT_TRIANGLE_WATERTIGHT, Precision::Float64}),
    [](const ::testing::TestParamInfo<Variant>& param) {
        return methodName(param.param.method) + (param.param.precision == Precision::Float64 ? "_f64" : "_f32");
    });

// Two triangles sharing the diagonal of a square; rays from random origins
// aimed exactly at float points on the diagonal. The point lies in the union
// of the two triangles, so at least one must report a hit: no cracks.
TEST(TriangleWatertightness, SharedEdgeHasNoCracks) {
    const glm::vec3 a{0, 0, 0}, b{1, 0, 0}, c{1, 1, 0}, d{0, 1, 0};  // diagonal a-c
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    std::vector<gpu::TestQuery> queries;
    const int rays = 2000;
    for (int i = 0; i < rays; ++i) {
        float s = 0.01f + 0.98f * unit(rng);  // away from the square's corners
        glm::vec3 target{s, s, 0};
        glm::vec3 origin{unit(rng) * 4 - 2, unit(rng) * 4 - 2, -1 - 3 * unit(rng)};
        glm::vec3 dir = target - origin;
        queries.push_back(triangleQuery(origin, dir, a, b, c, RT_TRIANGLE_WATERTIGHT));
        queries.push_back(triangleQuery(origin, dir, a, c, d, RT_TRIANGLE_WATERTIGHT));
    }
    std::vector<gpu::TestResult> results = runQueries(queries);
    int cracks = 0;
    for (int i = 0; i < rays; ++i) cracks += !isHit(results[2 * i]) && !isHit(results[2 * i + 1]);
    EXPECT_EQ(cracks, 0) << "of " << rays << " rays through the shared edge";
}

}  // namespace
}  // namespace rt::test
