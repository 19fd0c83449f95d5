// Case 5: degenerate and hostile inputs, for every method of every family.
// No reported hit may carry a non-finite t; degenerate triangles are never hit;
// NaN rays are never hit. (A crash would end the test program.)
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "gpu_test_env.h"
#include "stability_csv.h"

namespace rt::stability {
namespace {

const float kNaN = std::numeric_limits<float>::quiet_NaN();
const float kInf = std::numeric_limits<float>::infinity();

const std::pair<uint32_t, const char*> kTriangleMethods[] = {
    {RT_TRIANGLE_CRAMER, "cramer"}, {RT_TRIANGLE_MOLLER_TRUMBORE, "moller-trumbore"}, {RT_TRIANGLE_WATERTIGHT, "watertight"}};

struct Named {
    const char* name;
    gpu::TestQuery query;
    bool mustMiss;
};

void recordAndCheck(const char* method, const std::vector<Named>& cases, const std::vector<gpu::TestResult>& results) {
    for (size_t i = 0; i < cases.size(); ++i) {
        bool hit = test::isHit(results[i]);
        bool nonFiniteHit = hit && !std::isfinite(results[i].hit.x);
        bool failed = nonFiniteHit || (cases[i].mustMiss && hit);
        record({method, std::string("hostile/") + cases[i].name, "case=1", 1, failed ? 1u : 0u});
        EXPECT_FALSE(nonFiniteHit) << method << " " << cases[i].name << ": hit with t = " << results[i].hit.x;
        if (cases[i].mustMiss) {
            EXPECT_FALSE(hit) << method << " " << cases[i].name;
        }
    }
}

std::vector<Named> triangleCases(uint32_t m) {
    using test::triangleQuery;
    glm::vec3 up{0, 0, 1};
    return {
        {"zero-area-repeated-vertex", triangleQuery({0.2f, 0.2f, -1}, up, {0, 0, 0}, {1, 0, 0}, {1, 0, 0}, m), true},
        {"zero-area-collinear", triangleQuery({0.5f, 0, -1}, up, {0, 0, 0}, {1, 0, 0}, {2, 0, 0}, m), true},
        {"needle-aspect-1e6", triangleQuery({0.5f, 2.5e-7f, -1}, up, {0, 0, 0}, {1, 0, 0}, {0.5f, 1e-6f, 0}, m), false},
        {"ray-in-plane", triangleQuery({-1, 0.25f, 0}, {1, 0, 0}, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}, m), true},
        {"axis-parallel-x", triangleQuery({-1, 0.2f, 0.2f}, {1, 0, 0}, {0, 0, 0}, {0, 1, 0}, {0, 0, 1}, m), false},
        {"axis-parallel-neg-z", triangleQuery({0.2f, 0.2f, 1}, {0, 0, -1}, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}, m), false},
        {"nan-origin", triangleQuery({kNaN, 0.2f, -1}, up, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}, m), true},
        {"nan-direction", triangleQuery({0.2f, 0.2f, -1}, {kNaN, 0, 1}, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}, m), true},
        {"inf-direction", triangleQuery({0.2f, 0.2f, -1}, {0, 0, kInf}, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}, m), false},
        {"zero-direction", triangleQuery({0.2f, 0.2f, -1}, {0, 0, 0}, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}, m), true},
        // pbrt-v4 src/pbrt/shapes_test.cpp, TEST(Triangle, BadCases): a sliver whose
        // three vertices share x and z (zero area) that a ray with tMax 0.9999 must miss.
        {"pbrt-v4-bad-sliver",
         triangleQuery({-1081.47925f, 99.9999542f, 87.7701111f}, {-32.1072998f, -183.355865f, -144.607635f},
                       {-1113.45459f, -79.049614f, -56.2431908f}, {-1113.45459f, -87.0922699f, -56.2431908f},
                       {-1113.45459f, -79.2090149f, -56.2431908f}, m, 0.0f, 0.9999f),
         true},
        // The same sliver with no tMax: a triangle without area has no point to hit at any t.
        {"pbrt-v4-bad-sliver-unbounded",
         triangleQuery({-1081.47925f, 99.9999542f, 87.7701111f}, {-32.1072998f, -183.355865f, -144.607635f},
                       {-1113.45459f, -79.049614f, -56.2431908f}, {-1113.45459f, -87.0922699f, -56.2431908f},
                       {-1113.45459f, -79.2090149f, -56.2431908f}, m),
         true},
    };
}

TEST(HostileInputs, TrianglesNeverReportNonFiniteOrDegenerateHits) {
    for (auto [m, name] : kTriangleMethods)
        for (Precision p : {Precision::Float32, Precision::Float64}) {
            std::vector<Named> cases = triangleCases(m);
            std::vector<gpu::TestQuery> queries;
            for (const Named& c : cases) queries.push_back(c.query);
            std::string method = std::string(name) + (p == Precision::Float64 ? "-float64" : "");
            recordAndCheck(method.c_str(), cases, test::runQueries(queries, p));
        }
}

TEST(HostileInputs, SpheresAndCylindersNeverReportNonFiniteHits) {
    using test::cylinderQuery;
    using test::sphereQuery;
    for (uint32_t m : {uint32_t(RT_SPHERE_NAIVE), uint32_t(RT_SPHERE_STABLE)}) {
        std::vector<Named> cases = {
            {"sphere-nan-origin", sphereQuery({kNaN, 0, -5}, {0, 0, 1}, {0, 0, 0}, 1, m), true},
            {"sphere-nan-direction", sphereQuery({0, 0, -5}, {0, kNaN, 1}, {0, 0, 0}, 1, m), true},
            {"sphere-zero-direction", sphereQuery({0, 0, -5}, {0, 0, 0}, {0, 0, 0}, 1, m), true},
            {"sphere-inf-origin", sphereQuery({0, 0, -kInf}, {0, 0, 1}, {0, 0, 0}, 1, m), false},
            {"sphere-zero-radius", sphereQuery({0, 0, -5}, {0, 0, 1}, {0, 0, 0}, 0, m), false},
            {"sphere-axis-parallel", sphereQuery({0.5f, 0, -5}, {0, 0, 1}, {0, 0, 0}, 1, m), false},
        };
        std::vector<gpu::TestQuery> queries;
        for (const Named& c : cases) queries.push_back(c.query);
        recordAndCheck(m == RT_SPHERE_NAIVE ? "naive" : "stable", cases, test::runQueries(queries));
    }
    for (uint32_t m : {uint32_t(RT_CYLINDER_BASIC), uint32_t(RT_CYLINDER_ROBUST)}) {
        std::vector<Named> cases = {
            {"cylinder-nan-origin", cylinderQuery({kNaN, 0, -5}, {0, 0, 1}, {0, 0, 0}, {0, 0, 2}, 1, true, m), true},
            {"cylinder-nan-direction", cylinderQuery({0, 0, -5}, {kNaN, 0, 1}, {0, 0, 0}, {0, 0, 2}, 1, true, m), true},
            {"cylinder-zero-direction", cylinderQuery({0, 0, -5}, {0, 0, 0}, {0, 0, 0}, {0, 0, 2}, 1, true, m), true},
            {"cylinder-zero-height", cylinderQuery({0, 0, -5}, {0, 0, 1}, {0, 0, 0}, {0, 0, 0}, 1, true, m), false},
            {"cylinder-axis-parallel", cylinderQuery({0.5f, 0, -5}, {0, 0, 1}, {0, 0, 0}, {0, 0, 2}, 1, true, m), false},
            {"cylinder-in-cap-plane", cylinderQuery({-5, 0, 0}, {1, 0, 0}, {0, 0, 0}, {0, 0, 2}, 1, true, m), false},
        };
        std::vector<gpu::TestQuery> queries;
        for (const Named& c : cases) queries.push_back(c.query);
        recordAndCheck(m == RT_CYLINDER_BASIC ? "basic" : "robust", cases, test::runQueries(queries));
    }
}

}  // namespace
}  // namespace rt::stability
