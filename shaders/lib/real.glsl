// The precision of the intersection math. One source compiles for float32
// (the default renderer) and for float64 (the reference build): build with
// RT_REAL_DOUBLE=1 to get doubles. Shading always stays float.
#ifndef RT_REAL_GLSL
#define RT_REAL_GLSL

#if RT_REAL_DOUBLE
#define real double
#define rvec2 dvec2
#define rvec3 dvec3
#else
#define real float
#define rvec2 vec2
#define rvec3 vec3
#endif

// Largest finite float; used as "no hit yet" so comparisons stay finite.
const real REAL_MAX = real(3.402823466e38);

// NaN-safe range test: a NaN t fails every comparison and so is a miss.
bool inOpenRange(real t, real tMin, real tMax) { return t > tMin && t < tMax; }

real maxComponent(rvec3 v) { return max(max(v.x, v.y), v.z); }

#endif
