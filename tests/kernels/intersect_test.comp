#version 460
// Runs one intersection or offset routine per invocation on queries read from
// an SSBO: the renderer's own method dispatch (intersectSphere and friends,
// offsetRay), with the method chosen per query at run time.
#extension GL_GOOGLE_include_directive : require

#include "host_device.h"
#include "test_layout.h"
#include "lib/real.glsl"
#include "lib/ray.glsl"
#include "lib/intersect_sphere.glsl"
#include "lib/intersect_triangle.glsl"
#include "lib/intersect_cylinder.glsl"
#include "lib/offset.glsl"

layout(local_size_x = 64) in;
layout(std430, binding = TEST_BINDING_QUERIES) readonly buffer Queries { TestQuery queries[]; };
layout(std430, binding = TEST_BINDING_RESULTS) writeonly buffer Results { TestResult results[]; };
layout(push_constant) uniform Count { uint queryCount; };

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= queryCount) return;
    TestQuery q = queries[i];
    Ray ray;
    ray.origin = rvec3(q.origin.xyz);
    ray.dir = rvec3(q.dir.xyz);
    real tMin = real(q.origin.w);
    real tMax = real(q.dir.w);
    real t = real(0);
    bool found = false;
    vec4 hit = vec4(0.0);
    rvec3 n = rvec3(0);
    uint method = q.select.y;

    if (q.select.x == RT_PRIM_SPHERE) {
        rvec3 center = rvec3(q.a.xyz);
        real radius = real(q.a.w);
        found = intersectSphere(method, ray, center, radius, tMin, tMax, t);
        if (found) n = sphereNormal(rayAt(ray, t), center, radius);
    } else if (q.select.x == RT_PRIM_TRIANGLE) {
        rvec3 v0 = rvec3(q.a.xyz), v1 = rvec3(q.b.xyz), v2 = rvec3(q.c.xyz);
        rvec2 bary;
        // As the renderer: the watertight test skips zero-area triangles.
        bool zeroArea = method == RT_TRIANGLE_WATERTIGHT && triangleHasZeroArea(v0, v1, v2);
        found = intersectTriangle(method, ray, makeWatertightRay(ray.dir), v0, v1, v2, tMin, tMax, t, bary) && !zeroArea;
        hit.yz = vec2(bary);
        if (found) n = triangleNormal(v0, v1, v2);
    } else if (q.select.x == RT_PRIM_CYLINDER) {
        rvec3 base = rvec3(q.a.xyz), top = rvec3(q.b.xyz);
        real radius = real(q.a.w);
        int part;
        found = intersectCylinder(method, ray, base, top, radius, q.b.w != 0.0, tMin, tMax, t, part);
        hit.y = float(part);
        if (found) n = cylinderNormal(rayAt(ray, t), base, top, part);
    } else if (q.select.x == TEST_QUERY_OFFSET) {
        // The side is the one w points to, as a caller that knows only w would pick.
        rvec3 w = rvec3(q.a.xyz);
        rvec3 normal = rvec3(q.dir.xyz);
        if (dot(normal, w) < real(0)) normal = -normal;
        rvec3 origin = offsetRay(method, rvec3(q.origin.xyz), rvec3(q.b.xyz), normal, w, real(q.a.w));
        results[i].hit = vec4(0.0);
        results[i].normal = vec4(vec3(origin), 0.0);
        return;
    }
    hit.x = float(t);
    hit.w = found ? 1.0 : 0.0;
    results[i].hit = hit;
    results[i].normal = vec4(found ? vec3(normalize(n)) : vec3(0.0), 0.0);
}
