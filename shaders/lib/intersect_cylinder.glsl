// Ray/finite-cylinder intersection: axis from `base` to `top`, flat caps when
// `caps` is true. Each returns true, the nearest t in (tMin, tMax) and the part
// hit (CYLINDER_SIDE, CYLINDER_BASE_CAP or CYLINDER_TOP_CAP).
#ifndef RT_INTERSECT_CYLINDER_GLSL
#define RT_INTERSECT_CYLINDER_GLSL
#include "../host_device.h"
#include "ray.glsl"

const int CYLINDER_SIDE = RT_CYLINDER_PART_SIDE;
const int CYLINDER_BASE_CAP = RT_CYLINDER_PART_BASE_CAP;
const int CYLINDER_TOP_CAP = RT_CYLINDER_PART_TOP_CAP;

// Quilez's capped-cylinder intersector (iquilezles.org/articles/intersectors),
// the usual straightforward derivation, kept as the baseline:
// 1. Side: |ba × (oc + t d)|^2 = r^2 |ba|^2 written with dot products,
//    k2 = |ba|^2 |d|^2 - (ba·d)^2 (cancels for rays near the axis direction).
// 2. No real root: miss, before the caps are even looked at; for a ray parallel
//    to the axis k2 = k1 = 0 and the root is 0/0.
// 3. Near root on the side within the height: hit. Otherwise the one cap the
//    near root's height points at; then the far side root (seen from inside).
bool intersectCylinderBasic(Ray ray, rvec3 base, rvec3 top, real radius, bool caps,
                            real tMin, real tMax, out real t, out int part) {
    rvec3 ba = top - base;
    rvec3 oc = ray.origin - base;
    real baba = dot(ba, ba);
    real bard = dot(ba, ray.dir);
    real baoc = dot(ba, oc);
    real k2 = baba * dot(ray.dir, ray.dir) - bard * bard;
    real k1 = baba * dot(oc, ray.dir) - baoc * bard;
    real k0 = baba * dot(oc, oc) - baoc * baoc - radius * radius * baba;
    real h = k1 * k1 - k2 * k0;
    t = tMax;
    part = CYLINDER_SIDE;
    if (h < real(0)) return false;
    h = sqrt(h);
    real tNear = (-k1 - h) / k2;
    real y = baoc + tNear * bard;
    if (y > real(0) && y < baba && inOpenRange(tNear, tMin, tMax)) {
        t = tNear;
        return true;
    }
    if (caps) {
        real capY = y < real(0) ? real(0) : baba;
        real tCap = (capY - baoc) / bard;
        if (abs(k1 + k2 * tCap) < h && inOpenRange(tCap, tMin, tMax)) {
            t = tCap;
            part = capY == real(0) ? CYLINDER_BASE_CAP : CYLINDER_TOP_CAP;
            return true;
        }
    }
    real tFar = (-k1 + h) / k2;
    real yFar = baoc + tFar * bard;
    if (yFar > real(0) && yFar < baba && inOpenRange(tFar, tMin, tMax)) {
        t = tFar;
        return true;
    }
    return false;
}

// The robust variant:
// 1. Side coefficients from cross products (Lagrange's identity gives the same
//    quadratic): k2 = |ba × d|^2, k1 = (ba × oc)·(ba × d), k0 = |ba × oc|^2 - r^2|ba|^2,
//    so k2 is never negative and is exactly 0 only for a ray parallel to the axis.
// 2. k2 > 0: stable roots q = -(k1 + sign(k1) sqrt(h)), t = q / k2 and k0 / q;
//    keep the nearest whose height lies on the segment.
// 3. Each cap is its own plane test with a disk check, independent of the side,
//    so parallel and near-parallel rays still hit the caps.
bool intersectCylinderRobust(Ray ray, rvec3 base, rvec3 top, real radius, bool caps,
                             real tMin, real tMax, out real t, out int part) {
    rvec3 ba = top - base;
    rvec3 oc = ray.origin - base;
    real baba = dot(ba, ba);
    real bard = dot(ba, ray.dir);
    real baoc = dot(ba, oc);
    rvec3 bxd = cross(ba, ray.dir);
    rvec3 bxo = cross(ba, oc);
    real k2 = dot(bxd, bxd);
    real k1 = dot(bxo, bxd);
    real k0 = dot(bxo, bxo) - radius * radius * baba;
    // Straight-line code, no loops or early exits: on SIMD devices that run
    // lanes under a mask (lavapipe) both would cost every lane anyway, and
    // they keep the callers' loops over primitives from being unrolled.
    real h = k1 * k1 - k2 * k0;
    bool sideRoots = k2 > real(0) && h >= real(0);
    real sqrtH = sqrt(max(h, real(0)));
    real q = -(k1 + (k1 >= real(0) ? sqrtH : -sqrtH));
    real r0 = q / k2;
    real r1 = q != real(0) ? k0 / q : r0;
    real rootNear = min(r0, r1);
    real rootFar = max(r0, r1);
    real yNear = baoc + rootNear * bard;
    real yFar = baoc + rootFar * bard;
    bool nearOk = sideRoots && yNear >= real(0) && yNear <= baba && inOpenRange(rootNear, tMin, tMax);
    bool farOk = sideRoots && yFar >= real(0) && yFar <= baba && inOpenRange(rootFar, tMin, tMax);
    bool found = nearOk || farOk;
    t = nearOk ? rootNear : farOk ? rootFar : tMax;
    part = CYLINDER_SIDE;
    // Each cap in turn, base first, replacing the hit only when nearer.
    bool capTests = caps && bard != real(0);
    real tBase = (real(0) - baoc) / bard;
    rvec3 pBase = oc + tBase * ray.dir - rvec3(0);
    bool baseOk = capTests && inOpenRange(tBase, tMin, t) && dot(pBase, pBase) <= radius * radius;
    t = baseOk ? tBase : t;
    part = baseOk ? CYLINDER_BASE_CAP : part;
    real tTop = (baba - baoc) / bard;
    rvec3 pTop = oc + tTop * ray.dir - ba;
    bool topOk = capTests && inOpenRange(tTop, tMin, t) && dot(pTop, pTop) <= radius * radius;
    t = topOk ? tTop : t;
    part = topOk ? CYLINDER_TOP_CAP : part;
    return found || baseOk || topOk;
}

// Moves a computed hit point onto the part it hit: radially onto the wall, or
// along the axis onto a cap plane (pbrt-v3 §3.9.4), so the ulp-based ray
// offsets see an error of a few ulps of the cylinder's own coordinates.
rvec3 refineCylinderHit(rvec3 p, rvec3 base, rvec3 top, real radius, int part) {
    rvec3 ba = top - base;
    real baba = dot(ba, ba);
    if (part == CYLINDER_BASE_CAP) return p - ba * (dot(p - base, ba) / baba);
    if (part == CYLINDER_TOP_CAP) return p - ba * (dot(p - top, ba) / baba);
    rvec3 rel = p - base;
    rvec3 axial = ba * (dot(rel, ba) / baba);
    rvec3 radial = rel - axial;
    real len = length(radial);
    return len > real(0) ? base + axial + radial * (radius / len) : p;
}

// Whether a hit on the given part is on the inside of the surface. For the
// wall: the ray starts within the infinite cylinder, or it starts outside but
// its entry root lies beyond the segment, so it came in through an open end.
// For a cap: the ray leaves the slab through it (moves along its outward
// normal). Decided from the ray, not the sign of d·n, which rounding flips for
// grazing rays once coordinates are large against the radius; for a grazing
// ray from outside the entry root is the hit itself, on the segment.
bool cylinderHitFromInside(Ray ray, rvec3 base, rvec3 top, real radius, int part) {
    rvec3 ba = top - base;
    real bard = dot(ba, ray.dir);
    if (part == CYLINDER_BASE_CAP) return bard < real(0);
    if (part == CYLINDER_TOP_CAP) return bard > real(0);
    rvec3 oc = ray.origin - base;
    rvec3 bxo = cross(ba, oc);
    real baba = dot(ba, ba);
    real k0 = dot(bxo, bxo) - radius * radius * baba;
    if (k0 < real(0)) return true;
    rvec3 bxd = cross(ba, ray.dir);
    real k2 = dot(bxd, bxd);
    real k1 = dot(bxo, bxd);
    real tEntry = (-k1 - sqrt(max(real(0), k1 * k1 - k2 * k0))) / k2;
    real yEntry = dot(ba, oc) + tEntry * bard;
    return !(yEntry >= real(0) && yEntry <= baba);
}

// Unnormalized outward normal of the part hit.
rvec3 cylinderNormal(rvec3 hitPoint, rvec3 base, rvec3 top, int part) {
    rvec3 ba = top - base;
    if (part == CYLINDER_BASE_CAP) return -ba;
    if (part == CYLINDER_TOP_CAP) return ba;
    rvec3 p = hitPoint - base;
    return p - ba * (dot(p, ba) / dot(ba, ba));
}

// The test a method value selects (RT_CYLINDER_*).
bool intersectCylinder(uint method, Ray ray, rvec3 base, rvec3 top, real radius, bool caps, real tMin, real tMax,
                       out real t, out int part) {
    if (method == RT_CYLINDER_BASIC) return intersectCylinderBasic(ray, base, top, radius, caps, tMin, tMax, t, part);
    return intersectCylinderRobust(ray, base, top, radius, caps, tMin, tMax, t, part);
}

#endif
