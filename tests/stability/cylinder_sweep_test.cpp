// Case 3: capped cylinders hit by rays parallel to the axis and tilted from it
// by 1e-6 ... 1e-2 rad: through the base cap inside the radius, outside the
// radius, grazing the rim, and from an origin inside. The oracle solves the
// same ray in double in the cylinder's own frame (a 2D circle quadratic with
// the stable root of Numerical Recipes §5.6, and two cap planes). Rays whose
// nearest hit lies within 1e-5 radii of the rim are excluded: there the part
// (side or cap) is decided by rounding of the inputs themselves. So are rays
// that cross a cap plane that close to the rim.
#include <cmath>
#include <optional>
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

struct Frame {
    dvec3 base, axis, e1, e2;
    double height, radius;
};

Frame frameOf(glm::vec3 base, glm::vec3 top, float radius) {
    Frame f;
    f.base = dvec3(base);
    dvec3 ba = dvec3(top) - f.base;
    f.height = glm::length(ba);
    f.axis = ba / f.height;
    dvec3 helper = std::abs(f.axis.x) < 0.9 ? dvec3(1, 0, 0) : dvec3(0, 1, 0);
    f.e1 = glm::normalize(glm::cross(f.axis, helper));
    f.e2 = glm::cross(f.axis, f.e1);
    f.radius = double(radius);
    return f;
}

struct CylinderOracle {
    RayTruth ray;
    int part = RT_CYLINDER_PART_SIDE;
};

CylinderOracle oracle(const Frame& f, dvec3 o, dvec3 d) {
    dvec3 rel = o - f.base;
    dvec3 lo{glm::dot(rel, f.e1), glm::dot(rel, f.e2), glm::dot(rel, f.axis)};
    dvec3 ld{glm::dot(d, f.e1), glm::dot(d, f.e2), glm::dot(d, f.axis)};
    CylinderOracle best;
    best.ray.t = INFINITY;
    auto consider = [&](double t, int part) {
        if (t > 0 && t < best.ray.t) {
            best.ray.t = t;
            best.part = part;
            best.ray.hit = true;
        }
    };
    double a = ld.x * ld.x + ld.y * ld.y;
    double b = lo.x * ld.x + lo.y * ld.y;
    double c = lo.x * lo.x + lo.y * lo.y - f.radius * f.radius;
    double disc = b * b - a * c;
    if (a > 0 && disc >= 0) {
        double q = -(b + std::copysign(std::sqrt(disc), b));
        for (double t : {q / a, q != 0 ? c / q : q / a}) {
            double z = lo.z + t * ld.z;
            if (z >= 0 && z <= f.height) consider(t, RT_CYLINDER_PART_SIDE);
        }
    }
    if (ld.z != 0)
        for (int cap = 0; cap < 2; ++cap) {
            double t = ((cap ? f.height : 0.0) - lo.z) / ld.z;
            double x = lo.x + t * ld.x, y = lo.y + t * ld.y;
            if (x * x + y * y <= f.radius * f.radius) consider(t, cap ? RT_CYLINDER_PART_TOP_CAP : RT_CYLINDER_PART_BASE_CAP);
        }
    // Undecidable: the ray meets a cap plane within the band of the rim,
    // whether or not that crossing is the nearest hit.
    if (ld.z != 0)
        for (double capZ : {0.0, f.height}) {
            double t = (capZ - lo.z) / ld.z;
            double rho = std::hypot(lo.x + t * ld.x, lo.y + t * ld.y);
            if (t > 0 && std::abs(rho - f.radius) < 1e-5 * f.radius) best.ray.decidable = false;
        }
    return best;
}

enum class RayFamily { CapInside, OutsideRadius, GrazingRim, OriginInside };
struct FamilySpec {
    RayFamily family;
    const char* name;
};
const FamilySpec kFamilies[] = {{RayFamily::CapInside, "cap-inside"},
                                {RayFamily::OutsideRadius, "outside-radius"},
                                {RayFamily::GrazingRim, "grazing-rim"},
                                {RayFamily::OriginInside, "origin-inside"}};

struct Axis {
    glm::vec3 base, top;
    const char* name;
};

void sweepCylinder(const Axis& axis, RayFamily family, const char* familyName) {
    const float radius = 1.0f;
    Frame f = frameOf(axis.base, axis.top, radius);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> uni(0.0, 1.0);
    size_t count = raysPerPoint(1000);
    for (double tilt : {0.0, 1e-6, 1e-5, 1e-4, 1e-3, 1e-2}) {
        std::vector<gpu::TestQuery> queries;
        std::vector<RayTruth> truth;
        std::vector<int> parts;
        for (size_t i = 0; i < count; ++i) {
            double phi = 2 * M_PI * uni(rng);
            dvec3 radial = std::cos(phi) * f.e1 + std::sin(phi) * f.e2;
            double rho = 0, z = -3, dirSign = 1;
            switch (family) {
                case RayFamily::CapInside: rho = 0.98 * uni(rng); break;
                case RayFamily::OutsideRadius: rho = 1.02 + 0.5 * uni(rng); break;
                case RayFamily::GrazingRim: rho = 1.0 + 1e-3 * (2 * uni(rng) - 1); break;
                case RayFamily::OriginInside:
                    rho = 0.98 * uni(rng);
                    z = f.height * (0.1 + 0.8 * uni(rng));
                    dirSign = uni(rng) < 0.5 ? -1 : 1;
                    break;
            }
            double tiltPhi = 2 * M_PI * uni(rng);
            dvec3 sideways = std::cos(tiltPhi) * f.e1 + std::sin(tiltPhi) * f.e2;
            dvec3 dir = dirSign * (std::cos(tilt) * f.axis + std::sin(tilt) * sideways);
            glm::vec3 o = glm::vec3(f.base + rho * radial + z * f.axis);
            glm::vec3 d = glm::vec3(dir);
            CylinderOracle expected = oracle(f, dvec3(o), dvec3(d));
            truth.push_back(expected.ray);
            parts.push_back(expected.part);
            queries.push_back(test::cylinderQuery(o, d, axis.base, axis.top, radius, true, 0));
        }
        for (auto [method, name] : {std::pair{uint32_t(RT_CYLINDER_BASIC), "basic"},
                                    std::pair{uint32_t(RT_CYLINDER_ROBUST), "robust"}}) {
            for (gpu::TestQuery& q : queries) q.select.y = method;
            std::vector<gpu::TestResult> results = test::runQueries(queries);
            SweepRow row = scoreHits({name, std::string("cylinder/") + axis.name + "/" + familyName,
                                      sweepValue("tilt", tilt)},
                                     results, truth, [&](size_t i) { return int(results[i].hit.y) == parts[i]; });
            record(row);
            if (method == RT_CYLINDER_ROBUST) {
                EXPECT_EQ(row.failures, 0u) << "robust, " << axis.name << " " << familyName << " tilt " << tilt;
            }
        }
    }
}

const Axis kAxes[] = {{{0, 0, 0}, {0, 0, 2}, "z-axis"}, {{0.3f, -0.2f, 0.1f}, {1.3f, 1.8f, 2.1f}, "oblique-axis"}};

TEST(CylinderSweep, RobustHitsCapsAndSidesAtEveryTilt) {
    for (const Axis& axis : kAxes)
        for (const FamilySpec& fam : kFamilies) sweepCylinder(axis, fam.family, fam.name);
}

}  // namespace
}  // namespace rt::stability
