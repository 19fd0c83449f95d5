#include "user_geometry.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "surface.h"

namespace embree_ref {
namespace {

bool inOpenRange(float t, float tMin, float tMax) { return t > tMin && t < tMax; }

// The nearer root in (tMin, tMax), NaN roots never passing.
bool nearestRootInRange(float t0, float t1, float tMin, float tMax, float& t) {
    float lo = std::min(t0, t1), hi = std::max(t0, t1);
    if (inOpenRange(lo, tMin, tMax)) { t = lo; return true; }
    if (inOpenRange(hi, tMin, tMax)) { t = hi; return true; }
    return false;
}

// Haines, Günther, Akenine-Möller (RTG ch. 7):
// 1. f = o - c, beta = -f·d, a = d·d.
// 2. Discriminant a (r² - |f + (beta/a) d|²): no large squares cancel.
// 3. Stable roots q = beta + sign(beta) sqrt(disc): c/q and q/a.
bool intersectSphereStable(const Ray& ray, vec3 center, float radius, float tMin, float tMax, float& t) {
    vec3 f = ray.origin - center;
    float a = glm::dot(ray.dir, ray.dir);
    float beta = -glm::dot(f, ray.dir);
    vec3 l = f + (beta / a) * ray.dir;
    float r2 = radius * radius;
    float disc = a * (r2 - glm::dot(l, l));
    if (!(disc >= 0.0f)) return false;
    float c = glm::dot(f, f) - r2;
    float q = beta + (beta >= 0.0f ? std::sqrt(disc) : -std::sqrt(disc));
    if (q == 0.0f) return nearestRootInRange(0.0f, 0.0f, tMin, tMax, t);
    return nearestRootInRange(c / q, q / a, tMin, tMax, t);
}

// 1. Side quadratic from cross products: k2 = |ba × d|², k1 = (ba × oc)·(ba × d),
//    k0 = |ba × oc|² - r²|ba|²; stable roots, the nearer one on the segment.
// 2. Each cap a plane test with a disk check, replacing the hit when nearer.
bool intersectCylinderRobust(const Ray& ray, vec3 base, vec3 top, float radius, bool caps, float tMin, float tMax,
                             float& t, CylinderPart& part) {
    vec3 ba = top - base;
    vec3 oc = ray.origin - base;
    float baba = glm::dot(ba, ba);
    float bard = glm::dot(ba, ray.dir);
    float baoc = glm::dot(ba, oc);
    vec3 bxd = glm::cross(ba, ray.dir);
    vec3 bxo = glm::cross(ba, oc);
    float k2 = glm::dot(bxd, bxd);
    float k1 = glm::dot(bxo, bxd);
    float k0 = glm::dot(bxo, bxo) - radius * radius * baba;
    float h = k1 * k1 - k2 * k0;
    bool found = false;
    t = tMax;
    part = CylinderPart::Side;
    if (k2 > 0.0f && h >= 0.0f) {
        float sqrtH = std::sqrt(h);
        float q = -(k1 + (k1 >= 0.0f ? sqrtH : -sqrtH));
        float r0 = q / k2;
        float r1 = q != 0.0f ? k0 / q : r0;
        for (float root : {std::min(r0, r1), std::max(r0, r1)}) {
            float y = baoc + root * bard;
            if (!found && y >= 0.0f && y <= baba && inOpenRange(root, tMin, tMax)) {
                t = root;
                found = true;
            }
        }
    }
    if (caps && bard != 0.0f) {
        const struct { float planeY; vec3 center; CylinderPart part; } capPlanes[] = {
            {0.0f, vec3(0.0f), CylinderPart::BaseCap}, {baba, ba, CylinderPart::TopCap}};
        for (const auto& cap : capPlanes) {
            float tCap = (cap.planeY - baoc) / bard;
            vec3 pCap = oc + tCap * ray.dir - cap.center;
            if (inOpenRange(tCap, tMin, t) && glm::dot(pCap, pCap) <= radius * radius) {
                t = tCap;
                part = cap.part;
                found = true;
            }
        }
    }
    return found;
}

// Conservative boxes: a few ulps wider than the exact ones, as Embree's own
// boxes round outwards.
RTCBounds paddedBounds(vec3 lo, vec3 hi) {
    vec3 pad = 1e-6f * glm::max(glm::abs(lo), glm::abs(hi)) + vec3(1e-30f);
    lo -= pad;
    hi += pad;
    return {lo.x, lo.y, lo.z, 0.0f, hi.x, hi.y, hi.z, 0.0f};
}

void sphereBounds(const RTCBoundsFunctionArguments* args) {
    const auto& s = static_cast<const rt::Sphere*>(args->geometryUserPtr)[args->primID];
    *args->bounds_o = paddedBounds(s.center - vec3(s.radius), s.center + vec3(s.radius));
}

// The disks at both ends bound the cylinder: along axis i a disk of radius r
// normal to unit axis a reaches r·sqrt(1 - a_i²) either side of its centre.
void cylinderBounds(const RTCBoundsFunctionArguments* args) {
    const auto& c = static_cast<const rt::Cylinder*>(args->geometryUserPtr)[args->primID];
    vec3 a = glm::normalize(c.top - c.base);
    vec3 e = c.radius * glm::sqrt(glm::max(vec3(0.0f), vec3(1.0f) - a * a));
    *args->bounds_o = paddedBounds(glm::min(c.base, c.top) - e, glm::max(c.base, c.top) + e);
}

Ray rayOf(RTCRayN* rays, unsigned n, unsigned i) {
    return {{RTCRayN_org_x(rays, n, i), RTCRayN_org_y(rays, n, i), RTCRayN_org_z(rays, n, i)},
            {RTCRayN_dir_x(rays, n, i), RTCRayN_dir_y(rays, n, i), RTCRayN_dir_z(rays, n, i)}};
}

// Nearest hit of one primitive against every valid ray of the packet: a nearer
// hit shortens the ray (tfar) and records itself, as Embree's own geometry does.
template <class Test>
void intersectUser(const RTCIntersectFunctionNArguments* args, Test test) {
    RTCRayN* rays = RTCRayHitN_RayN(args->rayhit, args->N);
    RTCHitN* hits = RTCRayHitN_HitN(args->rayhit, args->N);
    for (unsigned i = 0; i < args->N; ++i) {
        if (!args->valid[i]) continue;
        float t = 0.0f, u = 0.0f;
        if (!test(rayOf(rays, args->N, i), RTCRayN_tnear(rays, args->N, i), RTCRayN_tfar(rays, args->N, i), t, u))
            continue;
        RTCRayN_tfar(rays, args->N, i) = t;
        RTCHitN_Ng_x(hits, args->N, i) = 0.0f;  // the shading point computes its own normal
        RTCHitN_Ng_y(hits, args->N, i) = 0.0f;
        RTCHitN_Ng_z(hits, args->N, i) = 0.0f;
        RTCHitN_u(hits, args->N, i) = u;
        RTCHitN_v(hits, args->N, i) = 0.0f;
        RTCHitN_primID(hits, args->N, i) = args->primID;
        RTCHitN_geomID(hits, args->N, i) = args->geomID;
        RTCHitN_instID(hits, args->N, i, 0) = args->context->instID[0];
    }
}

// Occlusion: a hit anywhere in (tnear, tfar) marks the ray with tfar = -inf.
template <class Test>
void occludedUser(const RTCOccludedFunctionNArguments* args, Test test) {
    for (unsigned i = 0; i < args->N; ++i) {
        if (!args->valid[i]) continue;
        float t = 0.0f, u = 0.0f;
        if (test(rayOf(args->ray, args->N, i), RTCRayN_tnear(args->ray, args->N, i),
                 RTCRayN_tfar(args->ray, args->N, i), t, u))
            RTCRayN_tfar(args->ray, args->N, i) = -INFINITY;
    }
}

auto sphereTest(const void* user, unsigned primID) {
    const rt::Sphere& s = static_cast<const rt::Sphere*>(user)[primID];
    return [&s](const Ray& ray, float tMin, float tMax, float& t, float&) {
        return intersectSphereStable(ray, s.center, s.radius, tMin, tMax, t);
    };
}

auto cylinderTest(const void* user, unsigned primID) {
    const rt::Cylinder& c = static_cast<const rt::Cylinder*>(user)[primID];
    return [&c](const Ray& ray, float tMin, float tMax, float& t, float& u) {
        CylinderPart part;
        bool found = intersectCylinderRobust(ray, c.base, c.top, c.radius, c.caps, tMin, tMax, t, part);
        u = float(int(part));
        return found;
    };
}

void sphereIntersect(const RTCIntersectFunctionNArguments* a) {
    intersectUser(a, sphereTest(a->geometryUserPtr, a->primID));
}
void sphereOccluded(const RTCOccludedFunctionNArguments* a) {
    occludedUser(a, sphereTest(a->geometryUserPtr, a->primID));
}
void cylinderIntersect(const RTCIntersectFunctionNArguments* a) {
    intersectUser(a, cylinderTest(a->geometryUserPtr, a->primID));
}
void cylinderOccluded(const RTCOccludedFunctionNArguments* a) {
    occludedUser(a, cylinderTest(a->geometryUserPtr, a->primID));
}

RTCGeometry userGeometry(RTCDevice device, const void* primitives, size_t count, RTCBoundsFunction bounds,
                         RTCIntersectFunctionN intersect, RTCOccludedFunctionN occluded) {
    RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_USER);
    rtcSetGeometryUserPrimitiveCount(geometry, unsigned(count));
    rtcSetGeometryUserData(geometry, const_cast<void*>(primitives));
    rtcSetGeometryBoundsFunction(geometry, bounds, nullptr);
    rtcSetGeometryIntersectFunction(geometry, intersect);
    rtcSetGeometryOccludedFunction(geometry, occluded);
    rtcCommitGeometry(geometry);
    return geometry;
}

}  // namespace

RTCGeometry sphereGeometry(RTCDevice device, const std::vector<rt::Sphere>& spheres) {
    return userGeometry(device, spheres.data(), spheres.size(), sphereBounds, sphereIntersect, sphereOccluded);
}

RTCGeometry cylinderGeometry(RTCDevice device, const std::vector<rt::Cylinder>& cylinders) {
    return userGeometry(device, cylinders.data(), cylinders.size(), cylinderBounds, cylinderIntersect,
                        cylinderOccluded);
}

}  // namespace embree_ref
