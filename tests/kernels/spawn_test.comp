#version 460
// Spawns one secondary ray per invocation with the renderer's own functions:
// primary ray -> the nearest hit of a scene of the query's primitive under
// the default methods (lib/trace.glsl's traceScene) -> its surface point
// (surfacePoint) -> normal facing the ray -> the shadow feeler above the
// horizon (lib/direct_light.glsl) or the mirror or refracted child
// (lib/spawn.glsl) -> the secondary ray, which is then traced against its own
// primitive (acne) and against an occluder (leaks), each as a one-primitive
// scene.
#extension GL_GOOGLE_include_directive : require

#include "host_device.h"
#include "test_layout.h"
#include "lib/real.glsl"
#include "lib/ray.glsl"

layout(local_size_x = 64) in;
layout(std430, binding = TEST_BINDING_QUERIES) readonly buffer Queries { SpawnQuery queries[]; };
layout(std430, binding = TEST_BINDING_RESULTS) writeonly buffer Results { SpawnResult results[]; };
layout(push_constant) uniform Count { uint queryCount; };

// The renderer's default methods for the hits; the query picks the offset.
#define SPHERE_METHOD RT_SPHERE_STABLE
#define TRIANGLE_METHOD RT_TRIANGLE_WATERTIGHT
#define CYLINDER_METHOD RT_CYLINDER_ROBUST
uint gOffsetMethod;
#define OFFSET_METHOD gOffsetMethod
#include "one_primitive_scene.glsl"
#include "lib/trace.glsl"

// The query's light (shadow feelers), the only one.
vec3 gLight;
uint lightCount() { return 1u; }
vec3 lightPosition(uint i) { return gLight; }
vec3 lightIntensity(uint i) { return vec3(1.0); }
#include "lib/direct_light.glsl"

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= queryCount) return;
    SpawnQuery q = queries[i];
    SpawnResult r;
    r.point = vec4(0.0);
    r.normal = vec4(0.0);
    r.spawnOrigin = vec4(0.0);
    r.spawnDir = vec4(0.0);
    OnePrimitive own = onePrimitive(q.select.x, q.a, q.b, q.c);
    gPrimitive = own;
    gOffsetMethod = q.select.y;
    gLight = q.light.xyz;

    Ray primary;
    primary.origin = rvec3(q.origin.xyz);
    primary.dir = rvec3(q.dir.xyz);
    SceneHit hit;
    if (!traceScene(primary, real(0), REAL_MAX, hit)) {
        results[i] = r;
        return;
    }
    SurfaceSample surface = surfacePoint(primary, hit).geometry;
    rvec3 p = surface.p;
    rvec3 n = normalize(surface.n);  // faces the primary ray, as in the renderer
    real epsilon = real(q.origin.w);

    Ray secondary;
    real tMax;
    if (q.select.w == SPAWN_SECONDARY_SHADOW) {
        if (!shadowFeeler(p, n, feelerBase(OFFSET_METHOD, surface, n, epsilon), rvec3(gLight), epsilon, secondary)) {
            r.point = vec4(vec3(p), 2.0);  // below the horizon: the renderer sends no feeler
            results[i] = r;
            return;
        }
        tMax = real(1);
    } else if (q.select.w == SPAWN_SECONDARY_REFRACTION) {
        secondary = refractedRay(OFFSET_METHOD, primary, surface, n, n, real(q.light.w), epsilon);
        tMax = REAL_MAX;
    } else {
        secondary = reflectedRay(OFFSET_METHOD, primary, surface, n, n, epsilon);
        tMax = REAL_MAX;
    }

    SceneHit ownHit;
    bool hitOwn = traceScene(secondary, real(0), tMax, ownHit);
    bool occludedByOther = false;
    if (q.select.z == 1u) {
        gPrimitive = onePrimitive(RT_PRIM_TRIANGLE, q.occluder0, q.occluder1, q.occluder2);
        occludedByOther = occluded(secondary, real(0), tMax);
    }
    r.point = vec4(vec3(p), 1.0);
    r.normal = vec4(vec3(n), hitOwn ? 1.0 : 0.0);
    r.spawnOrigin = vec4(vec3(secondary.origin), hitOwn ? float(ownHit.t) : 0.0);
    r.spawnDir = vec4(vec3(secondary.dir), occludedByOther ? 1.0 : 0.0);
    results[i] = r;
}
