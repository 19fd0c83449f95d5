// Rays and hit records shared by the intersection routines and the kernels.
#ifndef RT_RAY_GLSL
#define RT_RAY_GLSL
#include "real.glsl"

struct Ray {
    rvec3 origin;
    rvec3 dir;  // need not be unit length; t is in units of |dir|
};

rvec3 rayAt(Ray ray, real t) { return ray.origin + t * ray.dir; }

// Mirror direction r = d - 2 (d·n) n, n unit length.
rvec3 mirrorDirection(rvec3 d, rvec3 n) { return d - real(2) * dot(d, n) * n; }

// The reflected ray's direction at a hit whose unit geometric normal n faces
// the incoming ray, with unit shading normal ns (n itself when flat). A
// direction that would leave under the surface is not used: a smooth normal
// can tilt the mirror direction below the geometry, and for a grazing ray
// rounding can put d on the far side of the computed tangent plane, where the
// mirror direction is d itself in the limit.
rvec3 reflectedDirection(rvec3 d, rvec3 n, rvec3 ns) {
    rvec3 r = mirrorDirection(d, ns);
    if (dot(r, n) > real(0)) return r;
    r = mirrorDirection(d, n);
    if (dot(r, n) > real(0)) return r;
    return d;
}

#endif
