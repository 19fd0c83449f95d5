// Where a secondary (shadow or reflection) ray starts, given the hit point p,
// the unit geometric normal n on the side the new ray leaves through, and the
// new direction w. Each returns the origin. The caller picks the side: a
// shadow feeler or a reflection leaves on the side the incoming ray came from,
// which dot(n, w) cannot tell for a ray within rounding of the tangent plane.
#ifndef RT_OFFSET_GLSL
#define RT_OFFSET_GLSL
#include "../host_device.h"
#include "real.glsl"

// The assignment's shadow feeler: ε along the new direction itself. Once
// ε < ulp(|p|)/2 (|p| >= 2048 for ε = 1e-4 in float) p + εw rounds back to p.
rvec3 offsetRayFixed(rvec3 p, rvec3 w, real epsilon) { return p + epsilon * w; }

// A fixed ε along the normal on the outgoing side: independent of grazing
// angle, still blind to the magnitude of p.
rvec3 offsetRayNormal(rvec3 p, rvec3 n, real epsilon) { return p + epsilon * n; }

// ε scaled by the largest coordinate magnitude (at least 1), so the step stays
// a fixed number of ulps at any distance from the origin.
rvec3 offsetRayScaled(rvec3 p, rvec3 n, real epsilon) {
    real scale = max(real(1), maxComponent(abs(p)));
    return p + (epsilon * scale) * n;
}

// Wächter & Binder, "A Fast and Robust Method for Avoiding Self-Intersection",
// Ray Tracing Gems ch. 6 (2019):
// 1. Step each coordinate a fixed number of ulps (256 per unit normal
//    component) along the outgoing normal, by integer arithmetic on the float
//    bits, so the step adapts to the magnitude of each coordinate.
// 2. Near the origin (|p_i| < 1/32) ulps become tiny: use a fixed float step there.
// In the float64 build the same rule is applied to doubles: 256 double ulps
// are |p_i|·2^-44, with |p_i| floored at 1/32.
rvec3 offsetRayWachterBinder(rvec3 p, rvec3 no) {
#if RT_REAL_DOUBLE
    return p + no * (max(abs(p), rvec3(1.0 / 32.0)) * real(5.684341886080801e-14));
#else
    const float originRegion = 1.0 / 32.0;
    const float floatScale = 1.0 / 65536.0;
    const float intScale = 256.0;
    ivec3 ofi = ivec3(intScale * no);
    vec3 pi = intBitsToFloat(floatBitsToInt(p) + ivec3(p.x < 0.0 ? -ofi.x : ofi.x,
                                                         p.y < 0.0 ? -ofi.y : ofi.y,
                                                         p.z < 0.0 ? -ofi.z : ofi.z));
    return vec3(abs(p.x) < originRegion ? p.x + floatScale * no.x : pi.x,
                abs(p.y) < originRegion ? p.y + floatScale * no.y : pi.y,
                abs(p.z) < originRegion ? p.z + floatScale * no.z : pi.z);
#endif
}


// Pharr, Jakob, Humphreys, Physically Based Rendering 4th ed. §6.8.6
// (OffsetRayOrigin):
// 1. The hit point is exact to within pError per coordinate, so the exact
//    surface lies within the box p ± pError; step past that box along the
//    normal: d = |n|·pError.
// 2. Round each offset coordinate one more ulp away from p, so rounding the
//    sum p + offset cannot pull it back inside the box.
rvec3 offsetRayErrorBounds(rvec3 p, rvec3 pError, rvec3 n) {
    rvec3 offset = dot(abs(n), pError) * n;
    rvec3 po = p + offset;
    return rvec3(offset.x > real(0) ? nextUp(po.x) : offset.x < real(0) ? nextDown(po.x) : po.x,
                 offset.y > real(0) ? nextUp(po.y) : offset.y < real(0) ? nextDown(po.y) : po.y,
                 offset.z > real(0) ? nextUp(po.z) : offset.z < real(0) ? nextDown(po.z) : po.z);
}

// Dispatch on the RT_OFFSET_* method value (a specialization constant in the
// renderer, so only one branch survives compilation). pError is used by the
// error-bounds method only.
rvec3 offsetRay(uint method, rvec3 p, rvec3 pError, rvec3 n, rvec3 w, real epsilon) {
    if (method == RT_OFFSET_FIXED) return offsetRayFixed(p, w, epsilon);
    if (method == RT_OFFSET_NORMAL) return offsetRayNormal(p, n, epsilon);
    if (method == RT_OFFSET_SCALED) return offsetRayScaled(p, n, epsilon);
    if (method == RT_OFFSET_WACHTER_BINDER) return offsetRayWachterBinder(p, n);
    return offsetRayErrorBounds(p, pError, n);
}

#endif
