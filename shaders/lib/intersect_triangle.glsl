// Ray/triangle intersection. Each returns true, the t in (tMin, tMax) and the
// barycentric weights (b1, b2) of v1 and v2 (v0 gets 1 - b1 - b2).
// Degenerate (zero-area) triangles never report a hit.
#ifndef RT_INTERSECT_TRIANGLE_GLSL
#define RT_INTERSECT_TRIANGLE_GLSL
#include "../host_device.h"
#include "ray.glsl"

// The assignment's method (Shirley, Fundamentals of Computer Graphics §4.4.2):
// 1. e + t d = a + β(b - a) + γ(c - a) is the 3x3 system
//    [a-b | a-c | d] (β, γ, t)^T = a - e.
// 2. Solve by Cramer's rule: each unknown is a ratio of determinants, each
//    determinant a triple product.
// 3. Hit iff β > 0, γ > 0, β + γ < 1 (strict, as the assignment states) and t in range.
bool intersectTriangleCramer(Ray ray, rvec3 a, rvec3 b, rvec3 c, real tMin, real tMax,
                             out real t, out rvec2 bary) {
    rvec3 col1 = a - b;
    rvec3 col2 = a - c;
    rvec3 rhs = a - ray.origin;
    rvec3 c2xd = cross(col2, ray.dir);
    real det = dot(col1, c2xd);
    t = tMax;
    bary = rvec2(0);
    if (det == real(0)) return false;
    real beta = dot(rhs, c2xd) / det;
    real gamma = dot(col1, cross(rhs, ray.dir)) / det;
    real tHit = dot(col1, cross(col2, rhs)) / det;
    if (!(beta > real(0) && gamma > real(0) && beta + gamma < real(1))) return false;
    if (!inOpenRange(tHit, tMin, tMax)) return false;
    t = tHit;
    bary = rvec2(beta, gamma);
    return true;
}

// Möller & Trumbore, "Fast, Minimum Storage Ray/Triangle Intersection",
// JGT 2(1), 1997:
// 1. Edges e1 = v1 - v0, e2 = v2 - v0; p = d × e2; det = e1·p.
// 2. det == 0: the ray is parallel to the plane (or the triangle degenerate).
// 3. u = (o - v0)·p / det, v = d·((o - v0) × e1) / det, t = e2·q / det,
//    rejecting early on u and v outside [0, 1].
bool intersectTriangleMollerTrumbore(Ray ray, rvec3 v0, rvec3 v1, rvec3 v2, real tMin, real tMax,
                                     out real t, out rvec2 bary) {
    rvec3 e1 = v1 - v0;
    rvec3 e2 = v2 - v0;
    rvec3 p = cross(ray.dir, e2);
    real det = dot(e1, p);
    t = tMax;
    bary = rvec2(0);
    if (det == real(0)) return false;
    real invDet = real(1) / det;
    rvec3 s = ray.origin - v0;
    real u = dot(s, p) * invDet;
    if (!(u >= real(0) && u <= real(1))) return false;
    rvec3 q = cross(s, e1);
    real v = dot(ray.dir, q) * invDet;
    if (!(v >= real(0) && u + v <= real(1))) return false;
    real tHit = dot(e2, q) * invDet;
    if (!inOpenRange(tHit, tMin, tMax)) return false;
    t = tHit;
    bary = rvec2(u, v);
    return true;
}

// Per-ray setup of the watertight test: the axis permutation that makes the
// ray's dominant direction z and the shear that maps the ray onto +z, stored
// as the three rows of that linear map, so each vertex needs dot products
// rather than dynamically indexed components (which lavapipe turns into
// selects over all three). Row x is e_kx - Sx·e_kz: the dot product adds
// A[kx], -Sx·A[kz] and an exact 0, the same rounding as the paper's
// A[kx] - Sx·A[kz]; every triangle sharing a vertex gets the same value.
struct WatertightRay {
    rvec3 rowX;  // e_kx - Sx e_kz
    rvec3 rowY;  // e_ky - Sy e_kz
    rvec3 rowZ;  // Sz e_kz
};

rvec3 unitAxis(int k) { return rvec3(k == 0 ? 1 : 0, k == 1 ? 1 : 0, k == 2 ? 1 : 0); }

WatertightRay makeWatertightRay(rvec3 dir) {
    rvec3 ad = abs(dir);
    int kz = ad.x > ad.y ? (ad.x > ad.z ? 0 : 2) : (ad.y > ad.z ? 1 : 2);
    int kx = kz == 2 ? 0 : kz + 1;
    int ky = kx == 2 ? 0 : kx + 1;
    // Swapping kx and ky keeps the winding, so the sign tests below stay valid.
    if (dir[kz] < real(0)) {
        int tmp = kx;
        kx = ky;
        ky = tmp;
    }
    real sz = real(1) / dir[kz];
    WatertightRay wr;
    wr.rowX = unitAxis(kx) - (dir[kx] * sz) * unitAxis(kz);
    wr.rowY = unitAxis(ky) - (dir[ky] * sz) * unitAxis(kz);
    wr.rowZ = sz * unitAxis(kz);
    return wr;
}

// Woop, Benthin, Wald, "Watertight Ray/Triangle Intersection", JCGT 2(1), 2013:
// 1. Translate the vertices to the ray origin, permute so the ray runs along +z
//    and shear so it becomes the z axis itself.
// 2. The 2D edge functions U, V, W at the origin decide inside/outside. They are
//    `precise` so no compiler fuses them into FMAs differently for two triangles
//    sharing an edge: both then compute the same value with opposite signs. The
//    paper recomputes an edge function of exactly 0 in double; we do not: a 0
//    counts as inside for both triangles, so an edge stays closed either way
//    (the full stability sweep finds 0 cracks without it), and on lavapipe the
//    fallback ran under a mask on every test, costing ~25% of render time.
// 3. Mixed signs: miss (no backface culling). det = U + V + W = 0: degenerate.
// 4. t from the scaled z of the vertices, interpolated with U, V, W.
bool intersectTriangleWatertight(Ray ray, WatertightRay wr, rvec3 v0, rvec3 v1, rvec3 v2,
                                 real tMin, real tMax, out real t, out rvec2 bary) {
    t = tMax;
    bary = rvec2(0);
    rvec3 A = v0 - ray.origin;
    rvec3 B = v1 - ray.origin;
    rvec3 C = v2 - ray.origin;
    precise real Ax = dot(A, wr.rowX);
    precise real Ay = dot(A, wr.rowY);
    precise real Bx = dot(B, wr.rowX);
    precise real By = dot(B, wr.rowY);
    precise real Cx = dot(C, wr.rowX);
    precise real Cy = dot(C, wr.rowY);
    precise real U = Cx * By - Cy * Bx;
    precise real V = Ax * Cy - Ay * Cx;
    precise real W = Bx * Ay - By * Ax;
    if ((U < real(0) || V < real(0) || W < real(0)) && (U > real(0) || V > real(0) || W > real(0)))
        return false;
    real det = U + V + W;
    if (det == real(0)) return false;
    real Az = dot(A, wr.rowZ);
    real Bz = dot(B, wr.rowZ);
    real Cz = dot(C, wr.rowZ);
    real tHit = (U * Az + V * Bz + W * Cz) / det;
    if (!inOpenRange(tHit, tMin, tMax)) return false;
    t = tHit;
    bary = rvec2(V / det, W / det);
    return true;
}

// The hit point from the barycentrics rather than from o + t d: its error is
// then relative to the vertex coordinates (Wächter & Binder, RTG ch. 6).
rvec3 triangleHitPoint(rvec3 v0, rvec3 v1, rvec3 v2, rvec2 bary) {
    return v0 * (real(1) - bary.x - bary.y) + v1 * bary.x + v2 * bary.y;
}

// Unnormalized geometric normal; its orientation follows the vertex order.
rvec3 triangleNormal(rvec3 v0, rvec3 v1, rvec3 v2) { return cross(v1 - v0, v2 - v0); }

// A zero-area triangle (exactly collinear vertices) has no interior to hit;
// the watertight test assumes a non-degenerate triangle (JCGT §4.3) and would
// report pbrt-v4's sliver case as a hit, so its callers skip these first: the
// host decides which (host/scene/zero_area.cpp, GpuTriangle v0.w) and
// trace.glsl's testTriangleAt obeys the verdict.

// The test a method value selects (RT_TRIANGLE_*); wr is used by the watertight test only.
bool intersectTriangle(uint method, Ray ray, WatertightRay wr, rvec3 v0, rvec3 v1, rvec3 v2, real tMin, real tMax,
                       out real t, out rvec2 bary) {
    if (method == RT_TRIANGLE_CRAMER) return intersectTriangleCramer(ray, v0, v1, v2, tMin, tMax, t, bary);
    if (method == RT_TRIANGLE_MOLLER_TRUMBORE)
        return intersectTriangleMollerTrumbore(ray, v0, v1, v2, tMin, tMax, t, bary);
    return intersectTriangleWatertight(ray, wr, v0, v1, v2, tMin, tMax, t, bary);
}

#endif
