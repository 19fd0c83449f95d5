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
};

// γ(n) = n·u / (1 - n·u), u the unit roundoff (Higham, Accuracy and Stability
// of Numerical Algorithms §3.1): bounds the relative error of n roundings.
real gammaBound(int n) {
#if RT_REAL_DOUBLE
    const real u = real(1.1102230246251565e-16);  // 2^-53
#else
    const real u = real(5.9604644775390625e-8);   // 2^-24
#endif
    return real(n) * u / (real(1) - real(n) * u);
}

// Reprojected radially (refineSphereHit): the radial vector carries about five
// roundings of its own length, adding the centre one more.
SurfaceSample sphereSurface(Ray ray, real t, rvec3 center, real radius) {
    SurfaceSample s;
    s.p = refineSphereHit(rayAt(ray, t), center, radius);
    s.n = sphereNormal(s.p, center, radius);
    if (sphereHitFromInside(ray, center, radius)) s.n = -s.n;
    s.pError = gammaBound(7) * (abs(center) + rvec3(radius));
    return s;
}

// Interpolated from barycentrics: pbrt-v4's bound γ(7)·Σ|b_i·v_i|.
// Triangles are two-sided; the side is the sign of d·n, which for a normal
// computed from the vertices themselves is reliable.
SurfaceSample triangleSurface(Ray ray, rvec3 v0, rvec3 v1, rvec3 v2, rvec2 bary) {
    SurfaceSample s;
    s.p = triangleHitPoint(v0, v1, v2, bary);
    s.n = triangleNormal(v0, v1, v2);
    if (dot(s.n, ray.dir) > real(0)) s.n = -s.n;
    real b0 = real(1) - bary.x - bary.y;
    s.pError = gammaBound(7) * (abs(b0 * v0) + abs(bary.x * v1) + abs(bary.y * v2));
    return s;
}

// Reprojected onto the wall or a cap plane (refineCylinderHit): base + axial +
// radial, each a few roundings of coordinates no larger than |base| + |ba| + r.
SurfaceSample cylinderSurface(Ray ray, real t, rvec3 base, rvec3 top, real radius, int part) {
    SurfaceSample s;
    s.p = refineCylinderHit(rayAt(ray, t), base, top, radius, part);
    s.n = cylinderNormal(s.p, base, top, part);
    if (cylinderHitFromInside(ray, base, top, radius, part)) s.n = -s.n;
    s.pError = gammaBound(9) * (abs(base) + abs(top - base) + rvec3(radius) + abs(s.p));
    return s;
}

#endif
