// Direct light at a shading point (Whitted 1980's local term): the horizon
// test, one shadow feeler per light above the horizon, and the Phong terms of
// the lights whose feelers arrive unblocked.
//
// The lights are the including kernel's, as the primitives of trace.glsl are:
// before including this file (after trace.glsl) it defines the accessors
// declared below and the constant OFFSET_METHOD (an RT_OFFSET_* value). s is
// the surface sample of the hit and n its unit geometric normal facing the
// incoming ray, as in spawn.glsl.
#ifndef RT_DIRECT_LIGHT_GLSL
#define RT_DIRECT_LIGHT_GLSL
#include "../host_device.h"
#include "real.glsl"
#include "ray.glsl"
#include "surface.glsl"
#include "spawn.glsl"
#include "shading.glsl"
#include "trace.glsl"

uint lightCount();
vec3 lightPosition(uint i);
vec3 lightIntensity(uint i);

// The shadow feeler from base (the point's feelerBase) towards the light at
// `light`, reached at t = 1. A light on or below the horizon of the surface
// at p gets none: the function returns false and leaves feeler unset.
bool shadowFeeler(rvec3 p, rvec3 n, rvec3 base, rvec3 light, real epsilon, out Ray feeler) {
    bool above = dot(n, light - p) > real(0);
    if (above) feeler = feelerRay(OFFSET_METHOD, base, light, epsilon);
    return above;
}

// Adds to color the diffuse and specular light (shading normal nf, unit
// direction to the viewer v, material m) of every light whose feeler reaches
// the point unblocked; feelers counts the feelers traced.
void addDirectLight(SurfaceSample s, rvec3 n, vec3 nf, vec3 v, GpuMaterial m, real epsilon, inout vec3 color,
                    inout uint feelers) {
    rvec3 base = feelerBase(OFFSET_METHOD, s, n, epsilon);
    for (uint li = 0; li < lightCount(); ++li) {
        // A guarded body rather than `continue`, so the loop unrolls.
        rvec3 light = rvec3(lightPosition(li));
        Ray feeler;
        if (shadowFeeler(s.p, n, base, light, epsilon, feeler)) {
            ++feelers;
            if (!occluded(feeler, real(0), real(1)))
                color += phongDirectTerm(nf, normalize(vec3(light - s.p)), v, m.kdReflectivity.rgb, m.ks.rgb,
                                         m.kaShininess.w, lightIntensity(li));
        }
    }
}

#endif
