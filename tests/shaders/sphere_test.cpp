// Ray/sphere routines, run on the device through the test kernel. Expected
// values come from the geometry of each setup.
#include <cmath>

#include <gtest/gtest.h>

#include "gpu_test_env.h"

namespace rt::test {
namespace {

struct Variant {
    uint32_t method;
    Precision precision;
};

class SphereTest : public ::testing::TestWithParam<Variant> {
protected:
    gpu::TestResult run(glm::vec3 origin, glm::vec3 dir, glm::vec3 center, float radius, float tMin = 0.0f,
                        float tMax = 3.4e38f) {
        return runQueries({sphereQuery(origin, dir, center, radius, GetParam().method, tMin, tMax)},
                          GetParam().precision)[0];
    }
};

TEST_P(SphereTest, HeadOnHitIsDistanceToSurface) {
    gpu::TestResult r = run({0, 0, -5}, {0, 0, 1}, {0, 0, 0}, 1.0f);
    ASSERT_TRUE(isHit(r));
    EXPECT_NEAR(r.hit.x, 4.0f, 1e-5f);
    EXPECT_NEAR(r.normal.z, -1.0f, 1e-5f);
}

TEST_P(SphereTest, TIsInUnitsOfTheDirectionLength) {
    gpu::TestResult r = run({0, 0, -5}, {0, 0, 2}, {0, 0, 0}, 1.0f);
    ASSERT_TRUE(isHit(r));
    EXPECT_NEAR(r.hit.x, 2.0f, 1e-5f);
}

TEST_P(SphereTest, RayJustOutsideSilhouetteMisses) {
    EXPECT_FALSE(isHit(run({1.001f, 0, -5}, {0, 0, 1}, {0, 0, 0}, 1.0f)));
    EXPECT_FALSE(isHit(run({0, -1.001f, -5}, {0, 0, 1}, {0, 0, 0}, 1.0f)));
}

TEST_P(SphereTest, RayJustInsideSilhouetteHitsAtTheChordEntry) {
    // At offset x the entry point is z = -sqrt(1 - x^2): t = 5 - sqrt(1 - x^2).
    float x = 0.999f;
    gpu::TestResult r = run({x, 0, -5}, {0, 0, 1}, {0, 0, 0}, 1.0f);
    ASSERT_TRUE(isHit(r));
    EXPECT_NEAR(r.hit.x, 5.0f - std::sqrt(1.0f - x * x), 1e-4f);
}

TEST_P(SphereTest, OriginInsideHitsTheFarSide) {
    gpu::TestResult r = run({0, 0, 0}, {1, 0, 0}, {0, 0, 0}, 2.0f);
    ASSERT_TRUE(isHit(r));
    EXPECT_NEAR(r.hit.x, 2.0f, 1e-5f);
}

TEST_P(SphereTest, SphereBehindTheRayMisses) {
    EXPECT_FALSE(isHit(run({0, 0, 5}, {0, 0, 1}, {0, 0, 0}, 1.0f)));
}

TEST_P(SphereTest, HitBeyondTMaxOrBeforeTMinIsIgnored) {
    EXPECT_FALSE(isHit(run({0, 0, -5}, {0, 0, 1}, {0, 0, 0}, 1.0f, 0.0f, 3.9f)));
    // tMin past the entry point: the exit point at t = 6 is the hit.
    gpu::TestResult r = run({0, 0, -5}, {0, 0, 1}, {0, 0, 0}, 1.0f, 4.5f);
    ASSERT_TRUE(isHit(r));
    EXPECT_NEAR(r.hit.x, 6.0f, 1e-5f);
}

TEST_P(SphereTest, NaNDirectionNeverHits) {
    EXPECT_FALSE(isHit(run({0, 0, -5}, {std::nanf(""), 0, 1}, {0, 0, 0}, 1.0f)));
    EXPECT_FALSE(isHit(run({0, 0, -5}, {0, 0, 0}, {0, 0, 0}, 1.0f)));
}

std::string variantName(const ::testing::TestParamInfo<Variant>& info) {
    return std::string(info.param.method == RT_SPHERE_NAIVE ? "naive" : "stable") +
           (info.param.precision == Precision::Float64 ? "_f64" : "_f32");
}

INSTANTIATE_TEST_SUITE_P(Methods, SphereTest,
                         ::testing::Values(Variant{RT_SPHERE_NAIVE, Precision::Float32},
                                           Variant{RT_SPHERE_STABLE, Precision::Float32},
                                           Variant{RT_SPHERE_NAIVE, Precision::Float64},
                                           Variant{RT_SPHERE_STABLE, Precision::Float64}),
                         variantName);

// A unit sphere 1e4 units away, rays aimed at 0.9 and 1.1 radii from its
// centre: the stable discriminant decides every one correctly in float32.
TEST(SphereStability, StableMethodIsRightAtTenThousandUnits) {
    std::vector<gpu::TestQuery> queries;
    std::vector<bool> expectHit;
    const glm::vec3 center{0, 0, 1e4f};
    for (int i = 0; i < 64; ++i) {
        float angle = float(i) * 0.0981747704f;  // 2π/64
        for (float radius : {0.9f, 1.1f}) {
            glm::vec3 target = center + radius * glm::vec3(std::cos(angle), std::sin(angle), 0);
            queries.push_back(sphereQuery({0, 0, 0}, glm::normalize(target), center, 1.0f, RT_SPHERE_STABLE));
            expectHit.push_back(radius < 1.0f);
        }
    }
    std::vector<gpu::TestResult> results = runQueries(queries);
    for (size_t i = 0; i < results.size(); ++i) EXPECT_EQ(isHit(results[i]), expectHit[i]) << "ray " << i;
}

}  // namespace
}  // namespace rt::test
