// Ray/cylinder routines, run on the device through the test kernel. The
// cylinder: axis (0,0,0) -> (0,2,0), radius 1.
#include <cmath>

#include <gtest/gtest.h>

#include "gpu_test_env.h"

namespace rt::test {
namespace {

constexpr float kSide = float(RT_CYLINDER_PART_SIDE);

struct Variant {
    uint32_t method;
    Precision precision;
};

const glm::vec3 kBase{0, 0, 0}, kTop{0, 2, 0};

class CylinderTest : public ::testing::TestWithParam<Variant> {
protected:
    gpu::TestResult run(glm::vec3 origin, glm::vec3 dir, bool caps = true, glm::vec3 base = kBase,
                        glm::vec3 top = kTop, float radius = 1.0f) {
        return runQueries({cylinderQuery(origin, dir, base, top, radius, caps, GetParam().method)},
                          GetParam().precision)[0];
    }
};

TEST_P(CylinderTest, SideHitFromOutside) {
    gpu::TestResult r = run({0, 1, -5}, {0, 0, 1});
    ASSERT_TRUE(isHit(r));
    EXPECT_NEAR(r.hit.x, 4.0f, 1e-5f);
    EXPECT_EQ(r.hit.y, kSide);
    EXPECT_NEAR(r.normal.z, -1.0f, 1e-5f);
    EXPECT_NEAR(r.normal.y, 0.0f, 1e-5f);
}

TEST_P(CylinderTest, OffAxisSideHitMatchesTheCircle) {
    // x = 0.6: the wall is at z = -0.8, so t = 5 - 0.8.
    gpu::TestResult r = run({0.6f, 0.5f, -5}, {0, 0, 1});
    ASSERT_TRUE(isHit(r));
    EXPECT_NEAR(r.hit.x, 4.2f, 1e-5f);
}

TEST_P(CylinderTest, AboveOrBesideTheSegmentMisses) {
    EXPECT_FALSE(isHit(run({0, 2.001f, -5}, {0, 0, 1})));
    EXPECT_FALSE(isHit(run({1.001f, 1, -5}, {0, 0, 1})));
}

TEST_P(CylinderTest, OriginInsideHitsTheWall) {
    gpu::TestResult r = run({0, 1, 0}, {1, 0, 0});
    ASSERT_TRUE(isHit(r));
    EXPECT_NEAR(r.hit.x, 1.0f, 1e-5f);
}

TEST_P(CylinderTest, ObliqueRayThroughTheCap) {
    // From (0, 3, 0) towards (0.5, 2, 0): the top cap at t = 1.
    gpu::TestResult r = run({0, 3, 0}, {0.5f, -1, 0});
    ASSERT_TRUE(isHit(r));
    EXPECT_NEAR(r.hit.x, 1.0f, 1e-5f);
    EXPECT_EQ(r.hit.y, float(RT_CYLINDER_PART_TOP_CAP));
    EXPECT_NEAR(r.normal.y, 1.0f, 1e-5f);
}

TEST_P(CylinderTest, OpenCylinderIsSeenFromInsideThroughItsEnd) {
    // Enters the top opening at t = 0.5 (x = 0.5) and meets the inner wall at x = 1, t = 1.
    gpu::TestResult open = run({0, 2.5f, 0}, {1, -1, 0}, false);
    ASSERT_TRUE(isHit(open));
    EXPECT_NEAR(open.hit.x, 1.0f, 1e-5f);
    EXPECT_EQ(open.hit.y, kSide);
    gpu::TestResult closed = run({0, 2.5f, 0}, {1, -1, 0}, true);
    ASSERT_TRUE(isHit(closed));
    EXPECT_NEAR(closed.hit.x, 0.5f, 1e-5f);
}

TEST_P(CylinderTest, ZeroLengthCylinderNeverHits) {
    EXPECT_FALSE(isHit(run({0, 0, -5}, {0, 0, 1}, true, kBase, kBase)));
    EXPECT_FALSE(isHit(run({0, 5, 0}, {0, -1, 0}, true, kBase, kBase)));
}

std::string variantName(const ::testing::TestParamInfo<Variant>& info) {
    return std::string(info.param.method == RT_CYLINDER_BASIC ? "basic" : "robust") +
           (info.param.precision == Precision::Float64 ? "_f64" : "_f32");
}

INSTANTIATE_TEST_SUITE_P(Methods, CylinderTest,
                         ::testing::Values(Variant{RT_CYLINDER_BASIC, Precision::Float32},
                                           Variant{RT_CYLINDER_ROBUST, Precision::Float32},
                                           Variant{RT_CYLINDER_BASIC, Precision::Float64},
                                           Variant{RT_CYLINDER_ROBUST, Precision::Float64}),
                         variantName);

// Rays along the axis, exactly parallel and tilted by 1e-6 .. 1e-2 rad, from
// above the top cap at distances 0 (on the axis) and 0.5 (inside the radius):
// the robust test must hit the top cap at t = 3 / cos(tilt) for every one.
TEST(CylinderRobustness, AxisParallelAndTiltedRaysHitTheCap) {
    std::vector<gpu::TestQuery> queries;
    std::vector<float> expectedT;
    for (float offset : {0.0f, 0.5f})
        for (float tilt : {0.0f, 1e-6f, 1e-5f, 1e-4f, 1e-3f, 1e-2f}) {
            glm::vec3 dir{std::sin(tilt), -std::cos(tilt), 0};
            queries.push_back(cylinderQuery({offset, 5, 0}, dir, kBase, kTop, 1.0f, true, RT_CYLINDER_ROBUST));
            expectedT.push_back(3.0f / std::cos(tilt));
        }
    std::vector<gpu::TestResult> results = runQueries(queries);
    for (size_t i = 0; i < results.size(); ++i) {
        ASSERT_TRUE(isHit(results[i])) << "query " << i;
        EXPECT_EQ(results[i].hit.y, float(RT_CYLINDER_PART_TOP_CAP)) << "query " << i;
        EXPECT_NEAR(results[i].hit.x, expectedT[i], 1e-5f) << "query " << i;
    }
}

TEST(CylinderRobustness, AxisParallelRayOutsideTheRadiusMisses) {
    std::vector<gpu::TestResult> r = runQueries(
        {cylinderQuery({1.001f, 5, 0}, {0, -1, 0}, kBase, kTop, 1.0f, true, RT_CYLINDER_ROBUST)});
    EXPECT_FALSE(isHit(r[0]));
}

}  // namespace
}  // namespace rt::test
