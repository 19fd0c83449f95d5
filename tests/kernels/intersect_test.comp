#version 460
// Runs one intersection or offset routine per invocation on queries read from
// an SSBO: the renderer's own dispatch (lib/trace.glsl's traceFlat over a
// scene of the query's primitive, zero-area verdict included) and offsetRay,
// with the method chosen per query at run time.
#extension GL_GOOGLE_include_directive : require

#include "host_device.h"
#include "test_layout.h"
#include "lib/real.glsl"
#include "lib/ray.glsl"
#include "lib/offset.glsl"

layout(local_size_x = 64) in;
layout(std430, binding = TEST_BINDING_QUERIES) readonly buffer Queries { TestQuery queries[]; };
layout(std430, binding = TEST_BINDING_RESULTS) writeonly buffer Results { TestResult results[]; };
layout(push_constant) uniform Count { uint queryCount; };

// The query's method, for whichever kind its primitive is.
uint gMethod;
#define SPHERE_METHOD gMethod
#define TRIANGLE_METHOD gMethod
#define CYLINDER_METHOD gMethod
#include "one_primitive_scene.glsl"
#include "lib/trace.glsl"

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= queryCount) return;
    TestQuery q = queries[i];
    gMethod = q.select.y;
    if (q.select.x == TEST_QUERY_OFFSET) {
        // The side is the one w points to, as a caller that knows only w would pick.
        rvec3 w = rvec3(q.a.xyz);
        rvec3 normal = rvec3(q.dir.xyz);
        if (dot(normal, w) < real(0)) normal = -normal;
        rvec3 origin = offsetRay(gMethod, rvec3(q.origin.xyz), rvec3(q.b.xyz), normal, w, real(q.a.w));
        results[i].hit = vec4(0.0);
        results[i].normal = vec4(vec3(origin), 0.0);
        return;
    }

    gPrimitive = onePrimitive(q.select.x, q.a, q.b, q.c);
    Ray ray;
    ray.origin = rvec3(q.origin.xyz);
    ray.dir = rvec3(q.dir.xyz);
    SceneHit hit;
    bool found = traceFlat(ray, real(q.origin.w), real(q.dir.w), hit);
    rvec3 n = rvec3(0);
    vec4 result = vec4(found ? float(hit.t) : 0.0, 0.0, 0.0, found ? 1.0 : 0.0);
    if (found && hit.kind == RT_PRIM_SPHERE) {
        n = sphereNormal(rayAt(ray, hit.t), rvec3(q.a.xyz), real(q.a.w));
    } else if (found && hit.kind == RT_PRIM_TRIANGLE) {
        result.yz = vec2(hit.bary);
        n = triangleNormal(rvec3(q.a.xyz), rvec3(q.b.xyz), rvec3(q.c.xyz));
    } else if (found) {
        result.y = float(hit.cylinderPart);
        n = cylinderNormal(rayAt(ray, hit.t), rvec3(q.a.xyz), rvec3(q.b.xyz), hit.cylinderPart);
    }
    results[i].hit = result;
    results[i].normal = vec4(found ? vec3(normalize(n)) : vec3(0.0), 0.0);
}
