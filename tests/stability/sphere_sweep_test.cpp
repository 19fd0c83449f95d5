// Case 2: spheres far from the ray origin. Rays from near the origin are aimed
// across the silhouette (±1.2 radii); the oracle classifies each float32 ray in
// double with the Hearn & Baker form (Ray Tracing Gems ch. 7), whose error
// here is ~1e-16 |c|. Rays within 8 float ulps of the centre's coordinates of
// the silhouette are excluded: the float32 sphere itself is only known to
// half an ulp there, so no float method can be asked to decide them.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "exact_predicates.h"
#include "gpu_test_env.h"
#include "stability_csv.h"
#include "sweep_format.h"
#include "sweep_score.h"
#include "sweep_size.h"

namespace rt::stability {
namespace {

RayTruth oracle(dvec3 o, dvec3 d, dvec3 c, double r, double band) {
    dvec3 f = o - c;
    double a = glm::dot(d, d);
    double beta = -glm::dot(f, d);
    dvec3 l = f + (beta / a) * d;
    double dist = glm::length(l);
    RayTruth s{dist < r, std::abs(dist - r) > band, 0.0};
    if (s.hit) {
        double disc = a * (r * r - glm::dot(l, l));
        double q = beta + std::copysign(std::sqrt(disc), beta);
        double t0 = (glm::dot(f, f) - r * r) / q, t1 = q / a;
        s.t = std::min(t0, t1) > 0 ? std::min(t0, t1) : std::max(t0, t1);
    }
    return s;
}

struct Variant {
    uint32_t method;
    Precision precision;
    const char* name;
};
const Variant kVariants[] = {{RT_SPHERE_NAIVE, Precision::Float32, "naive"},
                             {RT_SPHERE_STABLE, Precision::Float32, "stable"},
                             {RT_SPHERE_NAIVE, Precision::Float64, "naive-float64"},
                             {RT_SPHERE_STABLE, Precision::Float64, "stable-float64"}};

double floatUlp(double x) {
    float f = float(std::abs(x));
    return double(std::nextafter(f, 2 * f + 1) - f);
}

void sweepSphere(const char* caseName, double radius, const std::vector<double>& distances, bool assertStable) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> uni(-1.2, 1.2);
    size_t count = raysPerPoint(4000);
    for (double distance : distances) {
        dvec3 axis = glm::normalize(dvec3(0.8, 0.45, -0.4));
        glm::vec3 center = glm::vec3(distance * axis);
        dvec3 cd = dvec3(center);
        dvec3 e1 = glm::normalize(glm::cross(axis, dvec3(0, 0, 1)));
        dvec3 e2 = glm::cross(axis, e1);
        double band = 8.0 * floatUlp(std::max({std::abs(cd.x), std::abs(cd.y), std::abs(cd.z)}));
        std::vector<gpu::TestQuery> queries;
        std::vector<RayTruth> truth;
        for (size_t i = 0; i < count; ++i) {
            glm::vec3 origin = glm::vec3(0.01 * uni(rng), 0.01 * uni(rng), 0.01 * uni(rng));
            dvec3 target = cd + radius * (uni(rng) * e1 + 0.3 * uni(rng) * e2);
            glm::vec3 dir = glm::vec3(target - dvec3(origin));
            truth.push_back(oracle(dvec3(origin), dvec3(dir), cd, radius, band));
            queries.push_back(test::sphereQuery(origin, dir, center, float(radius), 0));
        }
        for (const Variant& v : kVariants) {
            for (gpu::TestQuery& q : queries) q.select.y = v.method;
            SweepRow row = scoreHits({v.name, caseName, sweepValue("distance", distance)},
                                     test::runQueries(queries, v.precision), truth);
            record(row);
            if (assertStable && v.method == RT_SPHERE_STABLE) {
                EXPECT_EQ(row.failures, 0u) << v.name << " wrong hit/miss at distance " << distance;
            }
        }
    }
}

std::vector<double> unitSphereDistances() {
    if (fullSweep()) return {10, 30, 100, 300, 1e3, 3e3, 1e4, 3e4, 1e5};
    return {10, 100, 1e3, 1e4, 1e5};
}

TEST(SphereSweep, StableGetsNoHitOrMissWrongForAUnitSphereUpTo1e5) {
    sweepSphere("sphere-far/r=1", 1.0, unitSphereDistances(), true);
}

TEST(SphereSweep, StableGetsNoHitOrMissWrongForATinySphere) {
    sweepSphere("sphere-tiny/r=1e-3", 1e-3, {10.0}, true);
}

}  // namespace
}  // namespace rt::stability
