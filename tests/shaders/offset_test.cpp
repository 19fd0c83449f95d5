// Secondary-ray offsets, run on the device through the test kernel.
#include <cmath>

#include <gtest/gtest.h>

#include "gpu_test_env.h"

namespace rt::test {
namespace {

glm::vec3 newOrigin(const gpu::TestResult& r) { return {r.normal.x, r.normal.y, r.normal.z}; }

// The normal-based methods must leave through the side the new ray goes to,
// strictly, at every magnitude from 1e-3 to 1e5 (for "normal" only where its
// fixed ε is still representable, |p| < 512 with ε = 1e-4).
TEST(Offset, NormalBasedMethodsMoveToTheOutgoingSide) {
    for (uint32_t method : {uint32_t(RT_OFFSET_NORMAL), uint32_t(RT_OFFSET_SCALED), uint32_t(RT_OFFSET_WACHTER_BINDER)})
        for (float magnitude : {1e-3f, 1.0f, 100.0f, 1e4f, 1e5f}) {
            if (method == RT_OFFSET_NORMAL && magnitude > 512.0f) continue;
            for (float sign : {1.0f, -1.0f}) {
                glm::vec3 p{magnitude, -magnitude, magnitude};
                glm::vec3 n{0, 0, 1};
                glm::vec3 w = glm::normalize(glm::vec3{0.3f, 0.2f, sign});
                gpu::TestResult r = runQueries({offsetQuery(p, n, w, method)})[0];
                glm::vec3 o = newOrigin(r);
                EXPECT_GT(sign * (o.z - p.z), 0.0f) << "method " << method << " |p| " << magnitude;
                EXPECT_EQ(o.x, p.x);
                EXPECT_EQ(o.y, p.y);
            }
        }
}

TEST(Offset, WachterBinderStepIsAFewUlpsAtAnyMagnitude) {
    for (float magnitude : {1.0f, 1e3f, 1e5f}) {
        glm::vec3 p{0, 0, magnitude};
        gpu::TestResult r = runQueries({offsetQuery(p, {0, 0, 1}, {0, 0, 1}, RT_OFFSET_WACHTER_BINDER)})[0];
        float ulp = std::nextafter(magnitude, 2 * magnitude) - magnitude;
        float step = newOrigin(r).z - magnitude;
        EXPECT_EQ(step, 256.0f * ulp) << "|p| = " << magnitude;
    }
}

// Where the assignment's fixed ε breaks: at |p| = 2048, 1e-4 is below half an
// ulp (1.2e-4), so p + εw rounds back to p itself: the shadow ray starts on
// the surface.
TEST(Offset, FixedEpsilonStopsMovingPastOneThousandAndTwentyFour) {
    glm::vec3 p{2048.0f, 0, 0};
    gpu::TestResult r = runQueries({offsetQuery(p, {1, 0, 0}, {1, 0, 0}, RT_OFFSET_FIXED, 1e-4f)})[0];
    EXPECT_EQ(newOrigin(r).x, p.x);
    gpu::TestResult small = runQueries({offsetQuery({1, 0, 0}, {1, 0, 0}, {1, 0, 0}, RT_OFFSET_FIXED, 1e-4f)})[0];
    EXPECT_GT(newOrigin(small).x, 1.0f);
}

}  // namespace
}  // namespace rt::test
