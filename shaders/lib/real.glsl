// The precision of the intersection math. One source compiles for float32
// (the default renderer) and for float64 (the reference build): build with
// RT_REAL_DOUBLE=1 to get doubles. Shading always stays float.
#ifndef RT_REAL_GLSL
#define RT_REAL_GLSL

#if RT_REAL_DOUBLE
#define real double
#define rvec2 dvec2
#define rvec3 dvec3
#define rvec4 dvec4
#else
#define real float
#define rvec2 vec2
#define rvec3 vec3
#define rvec4 vec4
#endif

// Largest finite float; used as "no hit yet" so comparisons stay finite.
const real REAL_MAX = real(3.402823466e38);

// NaN-safe range test: a NaN t fails every comparison and so is a miss.
bool inOpenRange(real t, real tMin, real tMax) { return t > tMin && t < tMax; }

real maxComponent(rvec3 v) { return max(max(v.x, v.y), v.z); }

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

// The next representable value towards +infinity (float32), or a value above x
// by at least one ulp (float64, where bit arithmetic would need int64). A range
// (tMin, nextUp(x)) admits t == x, which nearest-hit tie breaking needs; the
// error-bounds offset rounds its coordinates outwards with nextUp / nextDown.
real nextUp(real x) {
#if RT_REAL_DOUBLE
    return x + max(abs(x) * real(2.220446049250313e-16), real(1e-300));
#else
    return x == 0.0 ? 1.4e-45 : uintBitsToFloat(floatBitsToUint(x) + (x > 0.0 ? 1u : 0xFFFFFFFFu));
#endif
}
real nextDown(real x) { return -nextUp(-x); }

#endif
