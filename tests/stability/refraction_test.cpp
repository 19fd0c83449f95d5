// Refraction through a flat interface, by the renderer's own spawn chain
// (tests/kernels/spawn_test.comp -> lib/spawn.glsl refractedRay): the
// transmitted direction against Snell's law computed here in double from the
// same float inputs, total internal reflection beyond the critical angle and
// not before it, and the child's origin on the side it leaves through.
#include <cmath>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>
#include <gtest/gtest.h>

#include "spawn_runner.h"

namespace rt::stability {
namespace {

using dvec3 = glm::dvec3;

// A large triangle in z = 0 whose outward normal, (v1 - v0) x (v2 - v0), is +z.
gpu::SpawnQuery interfaceQuery(dvec3 origin, dvec3 dir, float ior) {
    gpu::SpawnQuery q{};
    q.a = {-10.0f, -10.0f, 0.0f, 0.0f};
    q.b = {10.0f, -10.0f, 0.0f, 0.0f};
    q.c = {0.0f, 10.0f, 0.0f, 0.0f};
    q.origin = {float(origin.x), float(origin.y), float(origin.z), 1e-4f};
    q.dir = {float(dir.x), float(dir.y), float(dir.z), 0.0f};
    q.light = {0.0f, 0.0f, 0.0f, ior};
    q.select = {RT_PRIM_TRIANGLE, RT_OFFSET_ERROR_BOUNDS, 0, SPAWN_SECONDARY_REFRACTION};
    return q;
}

// A ray at incidence theta (radians) in the xz plane, arriving from outside
// (z > 0, moving to -z) or from inside (z < 0, moving to +z).
gpu::SpawnQuery incidence(double theta, bool fromOutside, float ior) {
    double side = fromOutside ? 1.0 : -1.0;
    dvec3 dir(std::sin(theta), 0.0, -side * std::cos(theta));
    return interfaceQuery(-2.0 * dir, dir, ior);
}

dvec3 xyz(gpu::vec4 v) { return {v.x, v.y, v.z}; }

// Snell's law for unit d against unit normal m facing it, in double.
bool snell(dvec3 d, dvec3 m, double eta, dvec3& t) {
    double c = -glm::dot(d, m);
    double k = 1.0 - eta * eta * (1.0 - c * c);
    if (k < 0.0) return false;
    t = eta * d + (eta * c - std::sqrt(k)) * m;
    return true;
}

TEST(Refraction, FlatInterfaceBendsByTheSnellAngleBothWays) {
    const float ior = 1.5f;
    std::vector<gpu::SpawnQuery> queries;
    std::vector<double> angles;
    for (double deg = 0.0; deg <= 80.0; deg += 5.0) angles.push_back(deg * M_PI / 180.0);
    for (bool outside : {true, false})
        for (double theta : angles) queries.push_back(incidence(theta, outside, ior));
    std::vector<gpu::SpawnResult> results = runSpawnQueries(queries);
    for (size_t i = 0; i < queries.size(); ++i) {
        const gpu::SpawnQuery& q = queries[i];
        const gpu::SpawnResult& r = results[i];
        ASSERT_EQ(r.point.w, 1.0f) << "query " << i << " missed the interface";
        bool outside = q.dir.z < 0.0f;
        dvec3 d = glm::normalize(xyz(q.dir));
        dvec3 m(0.0, 0.0, outside ? 1.0 : -1.0);
        double eta = outside ? 1.0 / ior : double(ior);
        dvec3 expected;
        double sinI = std::sqrt(d.x * d.x + d.y * d.y);
        if (!snell(d, m, eta, expected)) {
            // Leaving glass beyond the critical angle: the mirror direction.
            EXPECT_FALSE(outside);
            EXPECT_GT(sinI * ior, 1.0);
            expected = d - 2.0 * glm::dot(d, m) * m;
            EXPECT_LT(xyz(r.spawnOrigin).z, 0.0f) << "a totally reflected ray starts on the incoming side";
        } else {
            // Snell: sin t = eta sin i, on the far side.
            dvec3 t = glm::normalize(xyz(r.spawnDir));
            EXPECT_NEAR(std::sqrt(t.x * t.x + t.y * t.y), eta * sinI, 2e-6) << "query " << i;
            EXPECT_EQ(xyz(r.spawnOrigin).z > 0.0f, !outside) << "the refracted ray starts on the far side";
        }
        dvec3 got = glm::normalize(xyz(r.spawnDir));
        EXPECT_NEAR(glm::length(got - expected), 0.0, 2e-6) << "query " << i << " outside " << outside;
        EXPECT_EQ(r.normal.w, 0.0f) << "query " << i << ": the child hit its own interface again (acne)";
    }
}

TEST(Refraction, TotalInternalReflectionStartsExactlyAtTheCriticalAngle) {
    // Leaving glass of index n: critical angle asin(1/n). 1e-6 rad on either
    // side changes k = 1 - n^2 sin^2 i by about 2e-6, well above float rounding.
    for (float ior : {1.33f, 1.5f, 2.4f}) {
        const double critical = std::asin(1.0 / double(ior));
        std::vector<gpu::SpawnQuery> queries;
        for (double delta : {-1e-6, 1e-6}) queries.push_back(incidence(critical + delta, false, ior));
        std::vector<gpu::SpawnResult> r = runSpawnQueries(queries);
        for (size_t i = 0; i < 2; ++i) {
            dvec3 d = glm::normalize(xyz(queries[i].dir));
            // Decide with the float direction the kernel actually got.
            double sinI = std::sqrt(d.x * d.x + d.y * d.y);
            bool beyond = sinI * ior > 1.0;
            EXPECT_EQ(beyond, i == 1) << "the float direction fell on the other side of the critical angle";
            dvec3 t = glm::normalize(xyz(r[i].spawnDir));
            if (beyond) {
                EXPECT_LT(t.z, 0.0) << "ior " << ior << ": beyond the critical angle the ray reflects";
                EXPECT_LT(r[i].spawnOrigin.z, 0.0f);
            } else {
                EXPECT_GT(t.z, 0.0) << "ior " << ior << ": below the critical angle the ray leaves";
                EXPECT_GE(r[i].spawnOrigin.z, 0.0f);
                EXPECT_NEAR(std::sqrt(t.x * t.x + t.y * t.y), 1.0, 1e-5) << "it leaves almost grazing";
            }
        }
    }
}

TEST(Refraction, IndexOneGoesStraightThrough) {
    std::vector<gpu::SpawnQuery> queries;
    for (double deg : {0.0, 30.0, 60.0, 85.0}) {
        queries.push_back(incidence(deg * M_PI / 180.0, true, 1.0f));
        queries.push_back(incidence(deg * M_PI / 180.0, false, 1.0f));
    }
    std::vector<gpu::SpawnResult> r = runSpawnQueries(queries);
    for (size_t i = 0; i < queries.size(); ++i) {
        dvec3 d = glm::normalize(xyz(queries[i].dir));
        EXPECT_NEAR(glm::length(glm::normalize(xyz(r[i].spawnDir)) - d), 0.0, 1e-6) << "query " << i;
    }
}

}  // namespace
}  // namespace rt::stability
