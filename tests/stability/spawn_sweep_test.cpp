// Case 4: self-intersection. Each query is a primary ray onto one primitive at
// incidence θ; the spawn kernel intersects, refines, offsets and traces the
// secondary (shadow or reflection) ray exactly as the renderer does. Scored:
// acne: the secondary ray hits its own primitive. Every primitive here is
//   convex and seen from outside, so in exact arithmetic it never can.
// leak: an occluder triangle floats at gap g above the tangent plane at the
//   aimed point; the double oracle finds the secondary ray, started at the
//   refined hit point without any offset, crossing it, and the method's
//   offset secondary ray misses it (its origin was pushed past the occluder).
// Geometry at magnitude M = |p|: primitive size s = min(1, M/4) centred at
// distance M; g = max(s/100, M/2048): at least 2^11 float ulps of the
// coordinates, a gap a float scene can model and an offset must respect.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "exact_predicates.h"
#include "spawn_runner.h"
#include "stability_csv.h"
#include "sweep_format.h"
#include "sweep_size.h"

namespace rt::stability {
namespace {

enum class Primitive { Sphere, Triangle, CylinderSide, CylinderCap };
const std::pair<Primitive, const char*> kPrimitives[] = {{Primitive::Sphere, "sphere"},
                                                         {Primitive::Triangle, "triangle"},
                                                         {Primitive::CylinderSide, "cylinder-side"},
                                                         {Primitive::CylinderCap, "cylinder-cap"}};
const std::pair<uint32_t, const char*> kOffsets[] = {{RT_OFFSET_FIXED, "fixed"},
                                                     {RT_OFFSET_NORMAL, "normal"},
                                                     {RT_OFFSET_SCALED, "scaled"},
                                                     {RT_OFFSET_WACHTER_BINDER, "wachter-binder"},
                                                     {RT_OFFSET_ERROR_BOUNDS, "error-bounds"}};
const std::pair<uint32_t, const char*> kSecondaries[] = {{SPAWN_SECONDARY_SHADOW, "shadow"},
                                                         {SPAWN_SECONDARY_REFLECTION, "reflection"}};

gpu::vec4 v4(dvec3 v, double w) { return {float(v.x), float(v.y), float(v.z), float(w)}; }

struct Sampler {
    std::mt19937 rng{17};
    std::uniform_real_distribution<double> uni{0.0, 1.0};
    std::normal_distribution<double> gauss;
    dvec3 unit() { return glm::normalize(dvec3(gauss(rng), gauss(rng), gauss(rng))); }
    dvec3 tangent(dvec3 n) { return glm::normalize(glm::cross(n, unit())); }
};

// One query: the primitive (rounded to float), the exact aimed point and its
// normal in double, the primary ray, and the secondary set-up with occluder.
struct SpawnCase {
    gpu::SpawnQuery query{};
};

dvec3 xyz(gpu::vec4 v) { return {v.x, v.y, v.z}; }

// The oracle of a leak: the secondary ray started at the refined hit point
// itself (no offset), along the direction the kernel chose, crosses the
// occluder (double, filtered-exact). If so and the offset ray misses it, the
// offset alone let the light through.
bool occludedWithoutOffset(const gpu::SpawnQuery& q, const gpu::SpawnResult& r) {
    dvec3 p = xyz(r.point);
    dvec3 dir = q.select.w == SPAWN_SECONDARY_SHADOW ? xyz(q.light) - p : xyz(r.spawnDir);
    return rayCrossesTriangle(p, dir, xyz(q.occluder0), xyz(q.occluder1), xyz(q.occluder2)) == Crossing::Inside;
}

SpawnCase makeCase(Primitive kind, double magnitude, double angleDeg, uint32_t secondary, Sampler& s) {
    double size = std::min(1.0, magnitude / 4.0);
    dvec3 center = magnitude * glm::normalize(dvec3(0.6, -0.48, 0.64));
    SpawnCase c;
    gpu::SpawnQuery& q = c.query;
    dvec3 aimed, normal;
    if (kind == Primitive::Sphere) {
        q.a = v4(center, size);
        normal = s.unit();
        aimed = dvec3(glm::vec3(center)) + double(float(size)) * normal;
        q.select.x = RT_PRIM_SPHERE;
    } else if (kind == Primitive::Triangle) {
        normal = s.unit();
        dvec3 t1 = s.tangent(normal), t2 = glm::cross(normal, t1);
        glm::vec3 v[3];
        for (int k = 0; k < 3; ++k) {
            double a = 2.0 * M_PI * k / 3.0;
            v[k] = glm::vec3(center + 2.0 * size * (std::cos(a) * t1 + std::sin(a) * t2));
        }
        setTriangle(q, v[0], v[1], v[2]);
        double b1 = 0.1 + 0.4 * s.uni(s.rng), b2 = 0.1 + 0.4 * s.uni(s.rng);
        aimed = (1 - b1 - b2) * dvec3(v[0]) + b1 * dvec3(v[1]) + b2 * dvec3(v[2]);
        normal = glm::normalize(glm::cross(dvec3(v[1]) - dvec3(v[0]), dvec3(v[2]) - dvec3(v[0])));
        if (s.uni(s.rng) < 0.5) normal = -normal;  // either face
        q.select.x = RT_PRIM_TRIANGLE;
    } else {
        dvec3 axis = s.unit();
        glm::vec3 base = glm::vec3(center - size * axis), top = glm::vec3(center + size * axis);
        float radius = float(0.5 * size);
        q.a = v4(dvec3(base), radius);
        q.b = v4(dvec3(top), 1.0);
        dvec3 ba = dvec3(top) - dvec3(base);
        dvec3 exactAxis = glm::normalize(ba);
        dvec3 radial = s.tangent(exactAxis);
        if (kind == Primitive::CylinderSide) {
            aimed = dvec3(base) + (0.15 + 0.7 * s.uni(s.rng)) * ba + double(radius) * radial;
            normal = radial;
        } else {
            aimed = dvec3(top) + 0.8 * double(radius) * std::sqrt(s.uni(s.rng)) * radial;
            normal = exactAxis;
        }
        q.select.x = RT_PRIM_CYLINDER;
    }
    double theta = angleDeg * M_PI / 180.0;
    dvec3 t = s.tangent(normal);
    glm::vec3 origin = glm::vec3(aimed + 3.0 * size * (std::cos(theta) * normal + std::sin(theta) * t));
    dvec3 primaryDir = aimed - dvec3(origin);
    q.origin = v4(dvec3(origin), 1e-4);
    q.dir = v4(primaryDir, 0);
    dvec3 out;
    if (secondary == SPAWN_SECONDARY_SHADOW) {
        out = std::cos(theta) * normal + std::sin(theta) * s.tangent(normal);
    } else {
        dvec3 d = glm::normalize(primaryDir);
        out = d - 2.0 * glm::dot(d, normal) * normal;
    }
    double gap = std::max(size / 100.0, magnitude / 2048.0);
    double cosOut = glm::dot(out, normal);
    dvec3 crossing = aimed + (gap / cosOut) * out;
    // Wide enough that a ray started anywhere between the surface and the
    // occluder plane still crosses the triangle, not its edge.
    double tanOut = std::sqrt(std::max(0.0, 1.0 - cosOut * cosOut)) / cosOut;
    double occluderRadius = 4.0 * (gap * (1.0 + tanOut) + size);
    dvec3 o1 = s.tangent(normal), o2 = glm::cross(normal, o1);
    glm::vec3 occ[3];
    for (int k = 0; k < 3; ++k) {
        double a = 2.0 * M_PI * k / 3.0;
        occ[k] = glm::vec3(crossing + occluderRadius * (std::cos(a) * o1 + std::sin(a) * o2));
    }
    setOccluder(q, occ[0], occ[1], occ[2]);
    double lightDistance = 3.0 * gap / cosOut + 4.0 * size;
    q.light = v4(aimed + lightDistance * out, 0);
    q.select.z = 1;
    q.select.w = secondary;
    return c;
}

std::vector<double> magnitudes() {
    if (fullSweep()) return {1e-3, 3e-3, 1e-2, 3e-2, 0.1, 0.3, 1, 3, 10, 30, 100, 300, 1e3, 3e3, 1e4, 3e4, 1e5};
    return {1e-3, 1e-2, 0.1, 1, 10, 100, 1e3, 1e4, 1e5};
}

TEST(SpawnSweep, DefaultOffsetHasNoAcneAndNoLeaks) {
    Sampler sampler;
    size_t count = raysPerPoint(60);
    const double angles[] = {0.0, 80.0, 85.0, 89.0, 89.9};
    for (auto [kind, kindName] : kPrimitives)
        for (auto [secondary, secondaryName] : kSecondaries)
            for (double angle : angles) {
                std::vector<SpawnCase> cases;
                std::vector<gpu::SpawnQuery> queries;
                for (double m : magnitudes())
                    for (size_t i = 0; i < count; ++i) cases.push_back(makeCase(kind, m, angle, secondary, sampler));
                for (auto [offset, offsetName] : kOffsets)
                    for (const SpawnCase& c : cases) {
                        queries.push_back(c.query);
                        queries.back().select.y = offset;
                    }
                std::vector<gpu::SpawnResult> results = runSpawnQueries(queries);
                size_t k = 0;
                for (auto [offset, offsetName] : kOffsets)
                    for (double m : magnitudes()) {
                        std::string suffix = std::string(kindName) + "/" + secondaryName + "/" + sweepValue("angle", angle);
                        SweepRow acne{offsetName, "spawn-acne/" + suffix, sweepValue("p", m)};
                        SweepRow leak{offsetName, "spawn-leak/" + suffix, sweepValue("p", m)};
                        for (size_t i = 0; i < count; ++i, ++k) {
                            const gpu::SpawnResult& r = results[k];
                            bool spawned = r.point.w == 1.0f;
                            if (!spawned) {
                                ++acne.excluded;
                                ++leak.excluded;
                                continue;
                            }
                            ++acne.rays;
                            acne.failures += r.normal.w != 0.0f;
                            if (!occludedWithoutOffset(queries[k], r)) {
                                ++leak.excluded;
                                continue;
                            }
                            ++leak.rays;
                            leak.failures += r.spawnDir.w == 0.0f;
                        }
                        record(acne);
                        record(leak);
                        // The bar for the default offset: 0 acne and 0 leaks over the
                        // whole range. The other methods' failure points are only reported
                        // (docs/stability/failure_points.md).
                        if (offset == RT_OFFSET_ERROR_BOUNDS) {
                            EXPECT_EQ(acne.failures, 0u) << "acne: " << suffix << " |p| " << m;
                            EXPECT_EQ(leak.failures, 0u) << "leaks: " << suffix << " |p| " << m;
                        }
                    }
            }
}

}  // namespace
}  // namespace rt::stability
