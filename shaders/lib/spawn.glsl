// The secondary rays of a shading point: shadow feelers, the mirror child and
// the refracted child, each starting on the side of the surface it leaves
// through. s is the surface sample of the hit, n its unit geometric normal
// facing the incoming ray and ns the unit shading normal on the same side (n
// itself for flat surfaces); method is RT_OFFSET_* and epsilon the fixed ε of
// the fixed, normal and scaled offsets.
#ifndef RT_SPAWN_GLSL
#define RT_SPAWN_GLSL
#include "../host_device.h"
#include "real.glsl"
#include "ray.glsl"
#include "offset.glsl"
#include "surface.glsl"

// Where every shadow feeler of a shading point starts: the offsets along the
// normal do not depend on the feeler's direction, so one origin serves every
// light; the fixed offset steps along each feeler and so starts from p.
rvec3 feelerBase(uint method, SurfaceSample s, rvec3 n, real epsilon) {
    if (method == RT_OFFSET_FIXED) return s.p;
    return offsetRay(method, s.p, s.pError, n, n, epsilon);
}

// The feeler from a feelerBase towards a light, which it reaches at t = 1.
Ray feelerRay(uint method, rvec3 base, rvec3 lightPosition, real epsilon) {
    Ray feeler;
    feeler.origin = method == RT_OFFSET_FIXED ? offsetRayFixed(base, normalize(lightPosition - base), epsilon) : base;
    feeler.dir = lightPosition - feeler.origin;
    return feeler;
}

// The mirror child, on the incoming side.
Ray reflectedRay(uint method, Ray incoming, SurfaceSample s, rvec3 n, rvec3 ns, real epsilon) {
    Ray r;
    r.dir = reflectedDirection(incoming.dir, n, ns);
    r.origin = offsetRay(method, s.p, s.pError, n, r.dir, epsilon);
    return r;
}

// Snell's law in vector form (Whitted 1980; Heckbert & Hanrahan's
// formulation): u the unit incoming direction, m the unit normal facing it,
// eta = n_incident / n_transmitted, cos i = -u·m and k = 1 - eta²(1 - cos² i);
// the transmitted direction is eta·u + (eta·cos i - √k)·m, normalized. k < 0 is
// total internal reflection: no transmitted direction.
bool snellDirection(rvec3 u, rvec3 m, real eta, out rvec3 t) {
    real cosI = -dot(u, m);
    real k = real(1) - eta * eta * (real(1) - cosI * cosI);
    t = rvec3(0);
    if (k < real(0)) return false;
    t = normalize(eta * u + (eta * cosI - sqrt(k)) * m);
    return true;
}

// The refracted child. s.outside says whether the ray enters the material
// (eta = 1/ior) or leaves it (eta = ior); every surface separates its material
// from air. The child starts on the far side (offset along -n). On total
// internal reflection it is the mirror child instead, on the incoming side,
// and keeps the transmitted weight. A smooth normal can bend the refracted
// direction back to the incoming side of the geometry; then the geometric
// normal refracts it, for which the direction always leaves through the far
// side (t·n = -√k).
Ray refractedRay(uint method, Ray incoming, SurfaceSample s, rvec3 n, rvec3 ns, real ior, real epsilon) {
    real eta = s.outside ? real(1) / ior : ior;
    rvec3 u = normalize(incoming.dir);
    rvec3 t;
    bool transmitted = snellDirection(u, ns, eta, t);
    if (transmitted && !(dot(t, n) < real(0))) transmitted = snellDirection(u, n, eta, t);
    if (!transmitted || !(dot(t, n) < real(0))) return reflectedRay(method, incoming, s, n, ns, epsilon);
    Ray r;
    r.dir = t;
    r.origin = offsetRay(method, s.p, s.pError, -n, t, epsilon);
    return r;
}

#endif
