#version 460
// Spawns one secondary ray per invocation with the renderer's own functions:
// primary ray -> intersect (the renderer's default methods) -> refine the hit
// onto the surface -> normal facing the ray -> the spawn functions of
// lib/spawn.glsl (feeler, mirror or refracted child) -> the secondary ray,
// which is then traced against its own primitive (acne) and an occluder (leaks).
#extension GL_GOOGLE_include_directive : require

#include "host_device.h"
#include "test_layout.h"
#include "lib/real.glsl"
#include "lib/ray.glsl"
#include "lib/intersect_sphere.glsl"
#include "lib/intersect_triangle.glsl"
#include "lib/intersect_cylinder.glsl"
#include "lib/offset.glsl"
#include "lib/surface.glsl"
#include "lib/spawn.glsl"

layout(local_size_x = 64) in;
layout(std430, binding = TEST_BINDING_QUERIES) readonly buffer Queries { SpawnQuery queries[]; };
layout(std430, binding = TEST_BINDING_RESULTS) writeonly buffer Results { SpawnResult results[]; };
layout(push_constant) uniform Count { uint queryCount; };

// Nearest hit of the query's own primitive in (tMin, tMax) and the surface
// sample surfacePoint() makes of it.
bool hitPrimitive(SpawnQuery q, Ray ray, real tMin, real tMax, out real t, out SurfaceSample surface) {
    surface.p = rvec3(0);
    surface.n = rvec3(0);
    surface.pError = rvec3(0);
    surface.outside = true;
    if (q.select.x == RT_PRIM_SPHERE) {
        rvec3 center = rvec3(q.a.xyz);
        real radius = real(q.a.w);
        if (!intersectSphere(RT_SPHERE_STABLE, ray, center, radius, tMin, tMax, t)) return false;
        surface = sphereSurface(ray, t, center, radius);
        return true;
    }
    if (q.select.x == RT_PRIM_TRIANGLE) {
        rvec3 v0 = rvec3(q.a.xyz), v1 = rvec3(q.b.xyz), v2 = rvec3(q.c.xyz);
        rvec2 bary;
        if (triangleHasZeroArea(v0, v1, v2) ||
            !intersectTriangle(RT_TRIANGLE_WATERTIGHT, ray, makeWatertightRay(ray.dir), v0, v1, v2, tMin, tMax, t,
                               bary))
            return false;
        surface = triangleSurface(ray, v0, v1, v2, bary);
        return true;
    }
    rvec3 base = rvec3(q.a.xyz), top = rvec3(q.b.xyz);
    real radius = real(q.a.w);
    int part;
    if (!intersectCylinder(RT_CYLINDER_ROBUST, ray, base, top, radius, q.b.w != 0.0, tMin, tMax, t, part))
        return false;
    surface = cylinderSurface(ray, t, base, top, radius, part);
    return true;
}

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= queryCount) return;
    SpawnQuery q = queries[i];
    SpawnResult r;
    r.point = vec4(0.0);
    r.normal = vec4(0.0);
    r.spawnOrigin = vec4(0.0);
    r.spawnDir = vec4(0.0);

    Ray primary;
    primary.origin = rvec3(q.origin.xyz);
    primary.dir = rvec3(q.dir.xyz);
    real t;
    SurfaceSample surface;
    if (!hitPrimitive(q, primary, real(0), REAL_MAX, t, surface)) {
        results[i] = r;
        return;
    }
    rvec3 p = surface.p;
    rvec3 n = normalize(surface.n);  // faces the primary ray, as in the renderer
    uint method = q.select.y;
    real epsilon = real(q.origin.w);

    Ray secondary;
    real tMax;
    if (q.select.w == SPAWN_SECONDARY_SHADOW) {
        rvec3 lightPos = rvec3(q.light.xyz);
        if (!(dot(n, lightPos - p) > real(0))) {  // the renderer sends no feeler
            r.point = vec4(vec3(p), 2.0);
            results[i] = r;
            return;
        }
        secondary = feelerRay(method, feelerBase(method, surface, n, epsilon), lightPos, epsilon);
        tMax = real(1);
    } else if (q.select.w == SPAWN_SECONDARY_REFRACTION) {
        secondary = refractedRay(method, primary, surface, n, n, real(q.light.w), epsilon);
        tMax = REAL_MAX;
    } else {
        secondary = reflectedRay(method, primary, surface, n, n, epsilon);
        tMax = REAL_MAX;
    }

    real tOwn;
    SurfaceSample unused;
    bool ownHit = hitPrimitive(q, secondary, real(0), tMax, tOwn, unused);
    bool occluded = false;
    if (q.select.z == 1u) {
        real tOcc;
        rvec2 bary;
        occluded = intersectTriangle(RT_TRIANGLE_WATERTIGHT, secondary, makeWatertightRay(secondary.dir),
                                     rvec3(q.occluder0.xyz), rvec3(q.occluder1.xyz), rvec3(q.occluder2.xyz), real(0),
                                     tMax, tOcc, bary);
    }
    r.point = vec4(vec3(p), 1.0);
    r.normal = vec4(vec3(n), ownHit ? 1.0 : 0.0);
    r.spawnOrigin = vec4(vec3(secondary.origin), ownHit ? float(tOwn) : 0.0);
    r.spawnDir = vec4(vec3(secondary.dir), occluded ? 1.0 : 0.0);
    results[i] = r;
}
