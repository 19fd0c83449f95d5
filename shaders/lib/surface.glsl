// The point a nearest hit lands on, as the shading and the secondary rays use
// it: refined onto the surface, with its geometric normal turned towards the
// incoming ray (every surface is two-sided) and a conservative
// bound on the absolute error of each coordinate (pbrt-v4 §6.8), which the
// error-bounds ray offset steps over.
#ifndef RT_SURFACE_GLSL
#define RT_SURFACE_GLSL
#include "real.glsl"
#include "intersect_sphere.glsl"
#include "intersect_triangle.glsl"
#include "intersect_cylinder.glsl"

struct SurfaceSample {
    rvec3 p;        // the refined hit point
    rvec3 n;        // unnormalized geometric normal, facing the incoming ray
    rvec3 pError;   // |p_i - exact_i| <= pError_i
    bool outside;   // n is the outward normal: the ray arrives from outside
};

// Reprojected radially (refineSphereHit): the radial vector carries about five
// roundings of its own length, adding the centre one more.
SurfaceSample sphereSurface(Ray ray, real t, rvec3 center, real radius) {
    SurfaceSample s;
    s.p = refineSphereHit(rayAt(ray, t), center, radius);
    s.n = sphereNormal(s.p, center, radius);
    s.outside = !sphereHitFromInside(ray, center, radius);
    if (!s.outside) s.n = -s.n;
    s.pError = gammaBound(7) * (abs(center) + rvec3(radius));
    return s;
}

// Interpolated from barycentrics: pbrt-v4's bound γ(7)·Σ|b_i·v_i| for the
// point itself, plus a margin for the next ray's own test against this
// triangle. The watertight test computes t from the vertices relative to the
// origin, so its rounding grows with the triangle's extent L, not with p: an
// axis-aligned floor has a point error of exactly 0 along its normal, yet a
// ray leaving it is tested against vertices up to L away. γ(16)·L along the
// normal keeps such rays off the plane by more than that rounding (pbrt-v4
// instead rejects t below an error bound, which also drops real hits near
// the origin, in concave corners or under a close occluder).
// Triangles are two-sided; the side is the sign of d·n, which for a normal
// computed from the vertices themselves is reliable. The outward side is the
// one (v1 - v0) × (v2 - v0) points to: counter-clockwise seen from outside.
SurfaceSample triangleSurface(Ray ray, rvec3 v0, rvec3 v1, rvec3 v2, rvec2 bary) {
    SurfaceSample s;
    s.p = triangleHitPoint(v0, v1, v2, bary);
    s.n = triangleNormal(v0, v1, v2);
    s.outside = !(dot(s.n, ray.dir) > real(0));
    if (!s.outside) s.n = -s.n;
    real b0 = real(1) - bary.x - bary.y;
    rvec3 extent = max(max(abs(v1 - v0), abs(v2 - v0)), abs(v2 - v1));
    s.pError = gammaBound(7) * (abs(b0 * v0) + abs(bary.x * v1) + abs(bary.y * v2)) +
               rvec3(gammaBound(16) * maxComponent(extent));
    return s;
}

// Reprojected onto the wall or a cap plane (refineCylinderHit): base + axial +
// radial, each a few roundings of coordinates no larger than |base| + |ba| + r.
SurfaceSample cylinderSurface(Ray ray, real t, rvec3 base, rvec3 top, real radius, int part) {
    SurfaceSample s;
    s.p = refineCylinderHit(rayAt(ray, t), base, top, radius, part);
    s.n = cylinderNormal(s.p, base, top, part);
    s.outside = !cylinderHitFromInside(ray, base, top, radius, part);
    if (!s.outside) s.n = -s.n;
    s.pError = gammaBound(9) * (abs(base) + abs(top - base) + rvec3(radius) + abs(s.p));
    return s;
}

#endif
