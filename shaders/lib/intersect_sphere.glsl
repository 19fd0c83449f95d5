// Ray/sphere intersection. Each returns true and the nearest t in (tMin, tMax).
#ifndef RT_INTERSECT_SPHERE_GLSL
#define RT_INTERSECT_SPHERE_GLSL
#include "../host_device.h"
#include "ray.glsl"

// Picks the nearest of two roots inside (tMin, tMax); NaN roots never pass.
bool nearestRootInRange(real t0, real t1, real tMin, real tMax, out real t) {
    real lo = min(t0, t1);
    real hi = max(t0, t1);
    if (inOpenRange(lo, tMin, tMax)) { t = lo; return true; }
    if (inOpenRange(hi, tMin, tMax)) { t = hi; return true; }
    t = tMax;
    return false;
}

// The textbook quadratic, as the assignment derives it (the baseline):
// 1. |o + t d - c|^2 = r^2  =>  a t^2 + b t + c = 0 with b = 2 (o-c)·d.
// 2. Discriminant b^2 - 4ac: catastrophic cancellation when |o-c| >> r.
// 3. Roots (-b ± sqrt(disc)) / 2a: cancellation again in the smaller root.
bool intersectSphereNaive(Ray ray, rvec3 center, real radius, real tMin, real tMax, out real t) {
    rvec3 oc = ray.origin - center;
    real a = dot(ray.dir, ray.dir);
    real b = real(2) * dot(oc, ray.dir);
    real c = dot(oc, oc) - radius * radius;
    real disc = b * b - real(4) * a * c;
    if (!(disc >= real(0))) { t = tMax; return false; }
    real s = sqrt(disc);
    return nearestRootInRange((-b - s) / (real(2) * a), (-b + s) / (real(2) * a), tMin, tMax, t);
}

// Haines, Günther, Akenine-Möller, "Precision Improvements for Ray/Sphere
// Intersection", Ray Tracing Gems ch. 7 (2019):
// 1. f = o - c, beta = -f·d (half the usual b, sign flipped), a = d·d.
// 2. Discriminant in the form of Hearn & Baker: a (r^2 - |f + (beta/a) d|^2);
//    the vector from the centre to the ray's closest point is computed
//    directly, so no large squares cancel.
// 3. Stable roots (Numerical Recipes §5.6): q = beta + sign(beta) sqrt(disc),
//    t0 = c / q, t1 = q / a, so neither root subtracts nearly equal numbers.
bool intersectSphereStable(Ray ray, rvec3 center, real radius, real tMin, real tMax, out real t) {
    rvec3 f = ray.origin - center;
    real a = dot(ray.dir, ray.dir);
    real beta = -dot(f, ray.dir);
    rvec3 l = f + (beta / a) * ray.dir;
    real r2 = radius * radius;
    real disc = a * (r2 - dot(l, l));
    if (!(disc >= real(0))) { t = tMax; return false; }
    real c = dot(f, f) - r2;
    real q = beta + (beta >= real(0) ? sqrt(disc) : -sqrt(disc));
    if (q == real(0)) {
        // beta = 0 and disc = 0: the ray grazes the sphere at t = 0 exactly.
        return nearestRootInRange(real(0), real(0), tMin, tMax, t);
    }
    return nearestRootInRange(c / q, q / a, tMin, tMax, t);
}

// Moves a computed hit point radially onto the sphere (pbrt-v3 §3.9.4), so its
// error is a few ulps of the sphere's own coordinates, not of the ray's
// travel: what the ulp-based ray offsets assume.
rvec3 refineSphereHit(rvec3 p, rvec3 center, real radius) {
    rvec3 d = p - center;
    real len = length(d);
    return len > real(0) ? center + d * (radius / len) : p;
}

// Whether a hit (with tMin = 0) is on the inside of the sphere: exactly when
// the ray starts inside. Decided from the origin, not from the sign of d·n,
// which rounding flips for grazing rays once |p| >> radius.
bool sphereHitFromInside(Ray ray, rvec3 center, real radius) {
    rvec3 f = ray.origin - center;
    return dot(f, f) < radius * radius;
}

rvec3 sphereNormal(rvec3 hitPoint, rvec3 center, real radius) {
    return (hitPoint - center) / radius;
}

// The test a method value selects (RT_SPHERE_*; a specialization constant in
// the renderer, so one branch survives compilation).
bool intersectSphere(uint method, Ray ray, rvec3 center, real radius, real tMin, real tMax, out real t) {
    if (method == RT_SPHERE_NAIVE) return intersectSphereNaive(ray, center, radius, tMin, tMax, t);
    return intersectSphereStable(ray, center, radius, tMin, tMax, t);
}

#endif
