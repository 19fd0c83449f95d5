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

#endif
