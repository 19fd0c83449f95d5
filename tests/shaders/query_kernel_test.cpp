// The test environment compiles each query kernel once per binary and reuses
// it with new buffers. Compiling per call made the stability sweep spend 90 %
// of its CPU in lavapipe's compiler, and a niced run beside normal-priority
// work outlasted its ctest timeout (docs/testing.md).
#include <gtest/gtest.h>

#include "gpu_test_env.h"

namespace rt::test {
namespace {

// A ray from (0, 0, -z0) along +z meets the unit sphere at the origin at
// t = z0 - 1, exactly in float for these small integers.
std::vector<gpu::TestQuery> axialRays(float firstZ0, size_t count) {
    std::vector<gpu::TestQuery> queries;
    for (size_t i = 0; i < count; ++i)
        queries.push_back(sphereQuery({0, 0, -(firstZ0 + float(i))}, {0, 0, 1}, {0, 0, 0}, 1.0f, RT_SPHERE_STABLE));
    return queries;
}

TEST(QueryKernel, CompiledOnceAndReusedWithNewBuffers) {
    runQueries(axialRays(5, 1));
    runQueries(axialRays(5, 1), Precision::Float64);
    size_t compiled = queryKernelCompilations();
    for (int round = 0; round < 3; ++round)
        for (Precision precision : {Precision::Float32, Precision::Float64}) {
            float firstZ0 = 5.0f + 10.0f * float(round);
            size_t count = 70 + size_t(round);  // more than one group, a different count each round
            std::vector<gpu::TestResult> results = runQueries(axialRays(firstZ0, count), precision);
            ASSERT_EQ(results.size(), count);
            for (size_t i = 0; i < count; ++i) {
                EXPECT_TRUE(isHit(results[i])) << "ray " << i << " round " << round;
                EXPECT_EQ(results[i].hit.x, firstZ0 + float(i) - 1.0f) << "ray " << i << " round " << round;
            }
        }
    EXPECT_EQ(queryKernelCompilations(), compiled);
}

}  // namespace
}  // namespace rt::test
