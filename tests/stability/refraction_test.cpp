// Refraction through a flat interface, by the renderer's own spawn chain
// (tests/kernels/spawn_test.comp -> lib/spawn.glsl refractedRay): the
// transmitted direction against Snell's law computed here in double from the
// same float inputs, total internal reflection beyond the critical angle and
// not before it, and the child's origin on the side it leaves through. Then
// the sweeps of rays that cross surfaces, for every offset method (rows of
// the stability table; the default offset must never fail):
// - thin slab: the refracted ray must meet the slab's back face a gap g
//   beyond the entry (leak: its offset origin jumped past it) and must not
//   meet the entry face again (acne);
// - a ray bouncing inside a sphere: each internal mirror child must start
//   inside and meet the far wall a chord away, and the final refracted child
//   must start outside and never meet the sphere again;
// - a transparent cylinder seen along its axis: the child entering the top cap
//   meets the base cap a height away, and leaves through it.
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>
#include <gtest/gtest.h>

#include "exact_predicates.h"
#include "spawn_runner.h"
#include "stability_csv.h"
#include "sweep_format.h"
#include "sweep_size.h"

namespace rt::stability {
namespace {

using dvec3 = glm::dvec3;

// A large triangle in z = 0 whose outward normal, (v1 - v0) x (v2 - v0), is +z.
gpu::SpawnQuery interfaceQuery(dvec3 origin, dvec3 dir, float ior) {
    gpu::SpawnQuery q{};
    setTriangle(q, {-10.0f, -10.0f, 0.0f}, {10.0f, -10.0f, 0.0f}, {0.0f, 10.0f, 0.0f});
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

const std::pair<uint32_t, const char*> kOffsets[] = {{RT_OFFSET_FIXED, "fixed"},
                                                     {RT_OFFSET_NORMAL, "normal"},
                                                     {RT_OFFSET_SCALED, "scaled"},
                                                     {RT_OFFSET_WACHTER_BINDER, "wachter-binder"},
                                                     {RT_OFFSET_ERROR_BOUNDS, "error-bounds"}};
constexpr float kGlass = 1.5f;

gpu::vec4 v4(dvec3 v, double w = 0.0) { return {float(v.x), float(v.y), float(v.z), float(w)}; }
dvec3 rounded(dvec3 v) { return dvec3(glm::vec3(v)); }

struct Sampler {
    std::mt19937 rng{29};
    std::normal_distribution<double> gauss;
    std::uniform_real_distribution<double> uni{0.0, 1.0};
    dvec3 unit() { return glm::normalize(dvec3(gauss(rng), gauss(rng), gauss(rng))); }
    dvec3 tangent(dvec3 n) { return glm::normalize(glm::cross(n, unit())); }
};

// The centre of the geometry at magnitude m, off every axis.
dvec3 placed(double m) { return m * glm::normalize(dvec3(0.6, -0.48, 0.64)); }

// One failure count per offset method; the default offset must have none.
void recordAndCheck(SweepRow row, uint32_t offset) {
    record(row);
    if (offset == RT_OFFSET_ERROR_BOUNDS) {
        EXPECT_EQ(row.failures, 0u) << row.caseName << " " << row.difficulty << ": " << row.failures << " of "
                                    << row.rays;
    }
}

TEST(RefractionSweep, ThinSlabIsNeitherLeakedThroughNorReentered) {
    Sampler s;
    const size_t count = raysPerPoint(24);
    for (double m : {1.0, 10.0, 100.0, 1e3, 1e4, 1e5})
        for (double gapRatio : {1e-5, 1e-4, 1e-3, 1e-2, 1e-1})
            for (double angle : {0.0, 45.0, 80.0, 89.0}) {
                const double gap = gapRatio * m;
                std::vector<gpu::SpawnQuery> cases;
                for (size_t i = 0; i < count; ++i) {
                    dvec3 n = s.unit(), t1 = s.tangent(n), t2 = glm::cross(n, t1);
                    dvec3 p = placed(m);
                    double radius = 20.0 * gap + 0.01 * m;  // the refracted ray moves at most gap sideways
                    gpu::SpawnQuery q{};
                    // Entry face, outward +n (counter-clockwise about n); back face gap below it.
                    dvec3 v[3];
                    for (int k = 0; k < 3; ++k) {
                        double a = 2.0 * M_PI * k / 3.0 + 0.3;
                        v[k] = p + radius * (std::cos(a) * t1 + std::sin(a) * t2);
                    }
                    setTriangle(q, glm::vec3(v[0]), glm::vec3(v[1]), glm::vec3(v[2]));
                    setOccluder(q, glm::vec3(v[0] - gap * n), glm::vec3(v[2] - gap * n), glm::vec3(v[1] - gap * n));
                    double theta = angle * M_PI / 180.0;
                    dvec3 origin = p + 2.0 * radius * (std::cos(theta) * n + std::sin(theta) * t1);
                    q.origin = v4(origin, 1e-4);
                    q.dir = v4(p - origin);
                    q.light = {0.0f, 0.0f, 0.0f, kGlass};
                    q.select = {RT_PRIM_TRIANGLE, 0, 1, SPAWN_SECONDARY_REFRACTION};
                    cases.push_back(q);
                }
                std::vector<gpu::SpawnQuery> queries;
                for (auto [offset, name] : kOffsets)
                    for (gpu::SpawnQuery q : cases) {
                        q.select.y = offset;
                        queries.push_back(q);
                    }
                std::vector<gpu::SpawnResult> results = runSpawnQueries(queries);
                size_t k = 0;
                for (auto [offset, name] : kOffsets) {
                    std::string suffix = "slab/" + sweepValue("p", m) + "/" + sweepValue("angle", angle);
                    SweepRow acne{name, "refraction-acne/" + suffix, sweepValue("gap", gapRatio)};
                    SweepRow leak{name, "refraction-leak/" + suffix, sweepValue("gap", gapRatio)};
                    for (size_t i = 0; i < count; ++i, ++k) {
                        const gpu::SpawnQuery& q = queries[k];
                        const gpu::SpawnResult& r = results[k];
                        if (r.point.w != 1.0f) {
                            ++acne.excluded;
                            ++leak.excluded;
                            continue;
                        }
                        ++acne.rays;
                        acne.failures += r.normal.w != 0.0f;
                        Crossing crossing = rayCrossesTriangle(xyz(r.point), xyz(r.spawnDir), xyz(q.occluder0),
                                                               xyz(q.occluder1), xyz(q.occluder2));
                        if (crossing != Crossing::Inside) {
                            ++leak.excluded;
                            continue;
                        }
                        ++leak.rays;
                        leak.failures += r.spawnDir.w == 0.0f;
                    }
                    recordAndCheck(acne, offset);
                    recordAndCheck(leak, offset);
                }
            }
}

// One step inside a sphere: the spawn query of a ray from `origin` along `dir`.
gpu::SpawnQuery sphereStep(dvec3 center, double radius, dvec3 origin, dvec3 dir, uint32_t offset, uint32_t secondary) {
    gpu::SpawnQuery q{};
    q.a = v4(center, radius);
    q.origin = v4(origin, 1e-4);
    q.dir = v4(dir);
    q.light = {0.0f, 0.0f, 0.0f, kGlass};
    q.select = {RT_PRIM_SPHERE, offset, 0, secondary};
    return q;
}

TEST(RefractionSweep, RayLeavesASphereAfterInternalReflections) {
    // Inside a sphere every chord keeps its incidence angle; at 30° (below the
    // critical 41.8°) the mirror child bounces on inside and the refracted
    // child leaves. Four bounces, then out.
    Sampler s;
    const size_t count = raysPerPoint(24);
    const int bounces = 4;
    for (double m : {1e-2, 1.0, 100.0, 1e4, 1e5}) {
        const dvec3 center = rounded(placed(m));
        const double radius = double(float(std::min(1.0, m / 4.0)));
        for (auto [offset, name] : kOffsets) {
            SweepRow inside{name, "refraction-internal/sphere/bounce-inside", sweepValue("p", m)};
            SweepRow chord{name, "refraction-internal/sphere/bounce-reaches-far-wall", sweepValue("p", m)};
            SweepRow out{name, "refraction-internal/sphere/leaves", sweepValue("p", m)};
            std::vector<dvec3> origins, dirs;
            for (size_t i = 0; i < count; ++i) {
                // A chord at 30° to the normal, started at its midpoint.
                dvec3 n = s.unit(), t = s.tangent(n);
                double theta = 30.0 * M_PI / 180.0;
                dvec3 hit = center + radius * n;
                dvec3 dir = std::cos(theta) * n + std::sin(theta) * t;
                origins.push_back(hit - radius * std::cos(theta) * dir);
                dirs.push_back(dir);
            }
            const double chordLength = 2.0 * radius * std::cos(30.0 * M_PI / 180.0);
            for (int b = 0; b <= bounces; ++b) {
                bool last = b == bounces;
                std::vector<gpu::SpawnQuery> queries;
                for (size_t i = 0; i < count; ++i)
                    queries.push_back(sphereStep(center, radius, origins[i], dirs[i], offset,
                                                 last ? SPAWN_SECONDARY_REFRACTION : SPAWN_SECONDARY_REFLECTION));
                std::vector<gpu::SpawnResult> results = runSpawnQueries(queries);
                for (size_t i = 0; i < count; ++i) {
                    const gpu::SpawnResult& r = results[i];
                    if (r.point.w != 1.0f) continue;  // an earlier step already escaped; counted there
                    dvec3 o = xyz(r.spawnOrigin);
                    double distance = glm::length(o - center);
                    if (!last) {
                        ++inside.rays;
                        ++chord.rays;
                        inside.failures += !(distance < radius);
                        double reached = r.normal.w != 0.0f ? r.spawnOrigin.w * glm::length(xyz(r.spawnDir)) : 0.0;
                        // Not itself at t ~ 0 (acne) and not out (no hit): the far wall,
                        // a chord away up to the rounding of coordinates of size m.
                        chord.failures += !(reached > 0.5 * chordLength);
                    } else {
                        ++out.rays;
                        out.failures += !(distance > radius) || r.normal.w != 0.0f;
                    }
                    origins[i] = xyz(r.spawnOrigin);
                    dirs[i] = xyz(r.spawnDir);
                }
            }
            recordAndCheck(inside, offset);
            recordAndCheck(chord, offset);
            recordAndCheck(out, offset);
        }
    }
}

TEST(RefractionSweep, TransparentCylinderSeenAlongItsAxis) {
    Sampler s;
    const size_t count = raysPerPoint(24);
    for (double m : {1e-2, 1.0, 100.0, 1e4, 1e5}) {
        const double size = std::min(1.0, m / 4.0);
        for (auto [offset, name] : kOffsets) {
            SweepRow through{name, "refraction-axial/cylinder/enters-top-reaches-base", sweepValue("p", m)};
            SweepRow out{name, "refraction-axial/cylinder/leaves-base", sweepValue("p", m)};
            std::vector<gpu::SpawnQuery> entries;
            std::vector<double> heights;
            for (size_t i = 0; i < count; ++i) {
                dvec3 axis = s.unit();
                dvec3 base = rounded(placed(m) - size * axis), top = rounded(placed(m) + size * axis);
                dvec3 exactAxis = glm::normalize(top - base);
                float radius = float(0.5 * size);
                // Down the axis, a fifth of the radius off it, from beyond the top.
                dvec3 start = top + 0.2 * double(radius) * s.tangent(exactAxis) + 3.0 * size * exactAxis;
                gpu::SpawnQuery q{};
                q.a = v4(base, radius);
                q.b = v4(top, 1.0);
                q.origin = v4(start, 1e-4);
                q.dir = v4(-exactAxis);
                q.light = {0.0f, 0.0f, 0.0f, kGlass};
                q.select = {RT_PRIM_CYLINDER, offset, 0, SPAWN_SECONDARY_REFRACTION};
                entries.push_back(q);
                heights.push_back(glm::length(top - base));
            }
            std::vector<gpu::SpawnResult> first = runSpawnQueries(entries);
            std::vector<gpu::SpawnQuery> exits;
            for (size_t i = 0; i < count; ++i) {
                const gpu::SpawnResult& r = first[i];
                ++through.rays;
                double reached = r.normal.w != 0.0f ? r.spawnOrigin.w * glm::length(xyz(r.spawnDir)) : 0.0;
                bool ok = r.point.w == 1.0f && reached > 0.5 * heights[i];  // the base cap, not the top again
                through.failures += !ok;
                gpu::SpawnQuery q = entries[i];
                q.origin = v4(xyz(r.spawnOrigin), 1e-4);
                q.dir = v4(xyz(r.spawnDir));
                exits.push_back(q);
            }
            std::vector<gpu::SpawnResult> second = runSpawnQueries(exits);
            for (size_t i = 0; i < count; ++i) {
                const gpu::SpawnResult& r = second[i];
                if (r.point.w != 1.0f) continue;  // the entry already failed
                ++out.rays;
                dvec3 base = xyz(entries[i].a), top = xyz(entries[i].b);
                double along = glm::dot(xyz(r.spawnOrigin) - base, glm::normalize(top - base));
                out.failures += !(along < 0.0) || r.normal.w != 0.0f;
            }
            recordAndCheck(through, offset);
            recordAndCheck(out, offset);
        }
    }
}

}  // namespace
}  // namespace rt::stability
