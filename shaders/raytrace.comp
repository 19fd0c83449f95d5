#version 460
// The Whitted render kernel: one invocation per pixel of the current tile.
// Primary ray, nearest hit over every primitive, Phong with shadow feelers,
// and mirror reflection as an iterative loop carrying the reflection weight.
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_arithmetic : require
#extension GL_KHR_shader_subgroup_basic : require

#include "host_device.h"
#include "lib/real.glsl"
#include "lib/ray.glsl"
#include "lib/camera.glsl"
#include "lib/intersect_sphere.glsl"
#include "lib/intersect_triangle.glsl"
#include "lib/intersect_cylinder.glsl"
#include "lib/offset.glsl"
#include "lib/shading.glsl"

layout(local_size_x = RT_WORKGROUP_X, local_size_y = RT_WORKGROUP_Y, local_size_z = 1) in;

layout(constant_id = RT_SPEC_SPHERE_COUNT) const uint SPHERE_COUNT = 0;
layout(constant_id = RT_SPEC_TRIANGLE_COUNT) const uint TRIANGLE_COUNT = 0;
layout(constant_id = RT_SPEC_CYLINDER_COUNT) const uint CYLINDER_COUNT = 0;
layout(constant_id = RT_SPEC_LIGHT_COUNT) const uint LIGHT_COUNT = 0;
layout(constant_id = RT_SPEC_MAX_DEPTH) const uint MAX_DEPTH = 0;
layout(constant_id = RT_SPEC_TRIANGLE_METHOD) const uint TRIANGLE_METHOD = RT_TRIANGLE_WATERTIGHT;
layout(constant_id = RT_SPEC_SPHERE_METHOD) const uint SPHERE_METHOD = RT_SPHERE_STABLE;
layout(constant_id = RT_SPEC_CYLINDER_METHOD) const uint CYLINDER_METHOD = RT_CYLINDER_ROBUST;
layout(constant_id = RT_SPEC_OFFSET_METHOD) const uint OFFSET_METHOD = RT_OFFSET_WACHTER_BINDER;
layout(constant_id = RT_SPEC_COUNT_RAYS) const uint COUNT_RAYS = 0;
layout(constant_id = RT_SPEC_WRITE_AOVS) const uint WRITE_AOVS = 0;

layout(std140, binding = RT_BINDING_FRAME) uniform FrameBlock { FrameParams frame; };
layout(std430, binding = RT_BINDING_SPHERES) readonly buffer SphereBlock { GpuSphere spheres[]; };
layout(std430, binding = RT_BINDING_TRIANGLES) readonly buffer TriangleBlock { GpuTriangle triangles[]; };
layout(std430, binding = RT_BINDING_CYLINDERS) readonly buffer CylinderBlock { GpuCylinder cylinders[]; };
layout(std430, binding = RT_BINDING_MATERIALS) readonly buffer MaterialBlock { GpuMaterial materials[]; };
layout(std430, binding = RT_BINDING_LIGHTS) readonly buffer LightBlock { GpuLight lights[]; };
layout(std430, binding = RT_BINDING_OUTPUT) writeonly buffer OutputBlock { vec4 pixels[]; };
layout(std430, binding = RT_BINDING_COUNTERS) buffer CounterBlock { RayCounters counters; };
layout(std430, binding = RT_BINDING_AOVS) writeonly buffer AovBlock { vec4 aovs[]; };
layout(push_constant) uniform TileBlock { TileParams tile; };

const uint KIND_NONE = 0;
const uint KIND_SPHERE = 1;
const uint KIND_TRIANGLE = 2;
const uint KIND_CYLINDER = 3;

struct SceneHit {
    real t;
    uint kind;
    uint index;
    int cylinderPart;
    rvec2 bary;  // triangles: weights of v1, v2
};

// Nearest hit in (tMin, tMax) over all primitives; with anyHit the first hit
// found ends the walk (shadow feelers only need to know whether one exists).
bool traceScene(Ray ray, real tMin, real tMax, bool anyHit, out SceneHit hit) {
    hit.t = tMax;
    hit.kind = KIND_NONE;
    hit.index = 0;
    hit.cylinderPart = CYLINDER_SIDE;
    hit.bary = rvec2(0);
    real t;
    for (uint i = 0; i < SPHERE_COUNT; ++i) {
        vec4 cr = spheres[i].centerRadius;
        bool found = SPHERE_METHOD == RT_SPHERE_NAIVE
                         ? intersectSphereNaive(ray, rvec3(cr.xyz), real(cr.w), tMin, hit.t, t)
                         : intersectSphereStable(ray, rvec3(cr.xyz), real(cr.w), tMin, hit.t, t);
        if (found) {
            hit.t = t;
            hit.kind = KIND_SPHERE;
            hit.index = i;
            if (anyHit) return true;
        }
    }
    if (TRIANGLE_COUNT > 0) {
        WatertightRay wr;
        if (TRIANGLE_METHOD == RT_TRIANGLE_WATERTIGHT) wr = makeWatertightRay(ray.dir);
        for (uint i = 0; i < TRIANGLE_COUNT; ++i) {
            rvec3 v0 = rvec3(triangles[i].v0.xyz);
            rvec3 v1 = rvec3(triangles[i].v1.xyz);
            rvec3 v2 = rvec3(triangles[i].v2.xyz);
            rvec2 bary;
            bool found;
            if (TRIANGLE_METHOD == RT_TRIANGLE_CRAMER)
                found = intersectTriangleCramer(ray, v0, v1, v2, tMin, hit.t, t, bary);
            else if (TRIANGLE_METHOD == RT_TRIANGLE_MOLLER_TRUMBORE)
                found = intersectTriangleMollerTrumbore(ray, v0, v1, v2, tMin, hit.t, t, bary);
            else
                found = intersectTriangleWatertight(ray, wr, v0, v1, v2, tMin, hit.t, t, bary);
            if (found) {
                hit.t = t;
                hit.kind = KIND_TRIANGLE;
                hit.index = i;
                hit.bary = bary;
                if (anyHit) return true;
            }
        }
    }
    for (uint i = 0; i < CYLINDER_COUNT; ++i) {
        vec4 br = cylinders[i].baseRadius;
        vec4 tc = cylinders[i].topCaps;
        int part;
        bool found = CYLINDER_METHOD == RT_CYLINDER_BASIC
                         ? intersectCylinderBasic(ray, rvec3(br.xyz), rvec3(tc.xyz), real(br.w),
                                                  tc.w != 0.0, tMin, hit.t, t, part)
                         : intersectCylinderRobust(ray, rvec3(br.xyz), rvec3(tc.xyz), real(br.w),
                                                   tc.w != 0.0, tMin, hit.t, t, part);
        if (found) {
            hit.t = t;
            hit.kind = KIND_CYLINDER;
            hit.index = i;
            hit.cylinderPart = part;
            if (anyHit) return true;
        }
    }
    return hit.kind != KIND_NONE;
}

struct SurfacePoint {
    rvec3 p;  // on the surface to a few ulps of the primitive's coordinates
    rvec3 n;  // unnormalized geometric normal
    uint material;
};

// Point, normal and material of the nearest hit; computed once per hit, not per test.
SurfacePoint surfacePoint(Ray ray, SceneHit hit) {
    SurfacePoint s;
    rvec3 p = rayAt(ray, hit.t);
    if (hit.kind == KIND_SPHERE) {
        vec4 cr = spheres[hit.index].centerRadius;
        s.material = spheres[hit.index].material;
        s.p = refineSphereHit(p, rvec3(cr.xyz), real(cr.w));
        s.n = sphereNormal(s.p, rvec3(cr.xyz), real(cr.w));
    } else if (hit.kind == KIND_TRIANGLE) {
        GpuTriangle tri = triangles[hit.index];
        rvec3 v0 = rvec3(tri.v0.xyz), v1 = rvec3(tri.v1.xyz), v2 = rvec3(tri.v2.xyz);
        s.material = tri.material;
        s.p = triangleHitPoint(v0, v1, v2, hit.bary);
        s.n = triangleNormal(v0, v1, v2);
    } else {
        GpuCylinder cyl = cylinders[hit.index];
        rvec3 base = rvec3(cyl.baseRadius.xyz), top = rvec3(cyl.topCaps.xyz);
        s.material = cyl.material;
        s.p = refineCylinderHit(p, base, top, real(cyl.baseRadius.w), hit.cylinderPart);
        s.n = cylinderNormal(s.p, base, top, hit.cylinderPart);
    }
    return s;
}

void main() {
    uvec2 local = gl_GlobalInvocationID.xy;
    bool inTile = local.x < tile.size.x && local.y < tile.size.y;
    uint primaryRays = 0, shadowRays = 0, reflectionRays = 0;

    if (inTile) {
        uvec2 pixel = tile.origin + local;
        Ray ray;
        ray.origin = rvec3(frame.eye.xyz);
        ray.dir = rvec3(primaryRayDirection(pixel, frame.imageSize.xy, frame.forward.xyz,
                                            frame.rightScaled.xyz, frame.upScaled.xyz));
        primaryRays = 1;
        uint pixelIndex = local.y * tile.size.x + local.x;
        if (WRITE_AOVS != 0) {
            aovs[RT_AOV_VEC4S * pixelIndex + RT_AOV_NORMAL_DEPTH] = vec4(0.0);
            aovs[RT_AOV_VEC4S * pixelIndex + RT_AOV_ALBEDO] = vec4(0.0);
        }
        vec3 color = vec3(0.0);
        vec3 throughput = vec3(1.0);
        for (uint depth = 0; depth <= MAX_DEPTH; ++depth) {
            SceneHit hit;
            if (!traceScene(ray, real(0), REAL_MAX, false, hit)) {
                color += throughput * frame.background.rgb;
                break;
            }
            SurfacePoint surface = surfacePoint(ray, hit);
            rvec3 p = surface.p;
            rvec3 n = normalize(surface.n);
            if (dot(n, ray.dir) > real(0)) n = -n;  // two-sided: face the incoming ray
            GpuMaterial m = materials[surface.material];
            vec3 nf = vec3(n);
            vec3 v = -normalize(vec3(ray.dir));
            if (WRITE_AOVS != 0 && depth == 0) {
                float eyeDistance = float(distance(p, rvec3(frame.eye.xyz)));
                aovs[RT_AOV_VEC4S * pixelIndex + RT_AOV_NORMAL_DEPTH] = vec4(nf, eyeDistance);
                aovs[RT_AOV_VEC4S * pixelIndex + RT_AOV_ALBEDO] = vec4(m.kdReflectivity.rgb, 0.0);
            }

            vec3 localColor = ambientTerm(m.kaShininess.rgb, frame.ambient.rgb);
            for (uint li = 0; li < LIGHT_COUNT; ++li) {
                rvec3 toLight = rvec3(lights[li].position.xyz) - p;
                if (!(dot(n, toLight) > real(0))) continue;
                rvec3 shadowOrigin = offsetRay(OFFSET_METHOD, p, n, normalize(toLight),
                                               real(frame.offsetParams.x));
                Ray feeler;
                feeler.origin = shadowOrigin;
                feeler.dir = rvec3(lights[li].position.xyz) - shadowOrigin;  // light at t = 1
                ++shadowRays;
                SceneHit blocker;
                if (traceScene(feeler, real(0), real(1), true, blocker)) continue;
                localColor += phongDirectTerm(nf, normalize(vec3(toLight)), v, m.kdReflectivity.rgb,
                                         m.ks.rgb, m.kaShininess.w, lights[li].intensity.rgb);
            }
            color += throughput * localColor;

            float reflectivity = m.kdReflectivity.w;
            if (depth == MAX_DEPTH || !(reflectivity > 0.0)) break;
            throughput *= reflectivity;
            rvec3 r = mirrorDirection(ray.dir, n);
            ray.origin = offsetRay(OFFSET_METHOD, p, n, r, real(frame.offsetParams.x));
            ray.dir = r;
            ++reflectionRays;
        }
        pixels[pixelIndex] = vec4(color, 1.0);
    }

    if (COUNT_RAYS != 0) {
        // One atomic per subgroup rather than per invocation.
        uvec3 sums = subgroupAdd(uvec3(primaryRays, shadowRays, reflectionRays));
        if (subgroupElect()) {
            atomicAdd(counters.primary, sums.x);
            atomicAdd(counters.shadow, sums.y);
            atomicAdd(counters.reflection, sums.z);
        }
    }
}
