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
#include "lib/intersect_box.glsl"
#include "lib/surface.glsl"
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
layout(constant_id = RT_SPEC_OFFSET_METHOD) const uint OFFSET_METHOD = RT_OFFSET_ERROR_BOUNDS;
layout(constant_id = RT_SPEC_COUNT_RAYS) const uint COUNT_RAYS = 0;
layout(constant_id = RT_SPEC_USE_BVH) const uint USE_BVH = 0;
layout(constant_id = RT_SPEC_SPECIALIZED) const uint SPECIALIZED = 1;
layout(constant_id = RT_SPEC_WRITE_AOVS) const uint WRITE_AOVS = 0;

layout(std140, binding = RT_BINDING_FRAME) uniform FrameBlock { FrameParams frame; };
layout(binding = RT_BINDING_SPHERES) uniform samplerBuffer sphereTexels;
layout(binding = RT_BINDING_TRIANGLES) uniform samplerBuffer triangleTexels;
layout(binding = RT_BINDING_CYLINDERS) uniform samplerBuffer cylinderTexels;
layout(binding = RT_BINDING_MATERIALS) uniform samplerBuffer materialTexels;
layout(binding = RT_BINDING_LIGHTS) uniform samplerBuffer lightTexels;
layout(std430, binding = RT_BINDING_OUTPUT) writeonly buffer OutputBlock { vec4 pixels[]; };
layout(std430, binding = RT_BINDING_COUNTERS) buffer CounterBlock { RayCounters counters; };
layout(binding = RT_BINDING_BVH_NODES) uniform samplerBuffer bvhNodeTexels;
layout(binding = RT_BINDING_BVH_PRIMS) uniform usamplerBuffer bvhPrimitiveTexels;
layout(binding = RT_BINDING_NORMALS) uniform samplerBuffer normalTexels;
layout(std430, binding = RT_BINDING_AOVS) writeonly buffer AovBlock { vec4 aovs[]; };
layout(push_constant) uniform TileBlock { TileParams tile; };

// Texel k of element i of a scene array (host_device.h, RT_TEXELS_*).
vec4 texel(samplerBuffer array, uint texelsPerElement, uint i, uint k) {
    return texelFetch(array, int(texelsPerElement * i + k));
}
uint texelUint(samplerBuffer array, uint texelsPerElement, uint i, uint k) {
    return floatBitsToUint(texel(array, texelsPerElement, i, k).x);
}

vec4 sphereCenterRadius(uint i) { return texel(sphereTexels, RT_TEXELS_SPHERE, i, 0); }
uint sphereMaterial(uint i) { return texelUint(sphereTexels, RT_TEXELS_SPHERE, i, 1); }
vec4 triangleVertex(uint i, uint k) { return texel(triangleTexels, RT_TEXELS_TRIANGLE, i, k); }
uvec2 triangleMaterialNormals(uint i) { return floatBitsToUint(texel(triangleTexels, RT_TEXELS_TRIANGLE, i, 3).xy); }
vec4 cylinderBaseRadius(uint i) { return texel(cylinderTexels, RT_TEXELS_CYLINDER, i, 0); }
vec4 cylinderTopCaps(uint i) { return texel(cylinderTexels, RT_TEXELS_CYLINDER, i, 1); }
uint cylinderMaterial(uint i) { return texelUint(cylinderTexels, RT_TEXELS_CYLINDER, i, 2); }
vec3 vertexNormal(uint i, uint k) { return texel(normalTexels, RT_TEXELS_VERTEX_NORMALS, i, k).xyz; }
vec3 lightPosition(uint i) { return texel(lightTexels, RT_TEXELS_LIGHT, i, 0).xyz; }
vec3 lightIntensity(uint i) { return texel(lightTexels, RT_TEXELS_LIGHT, i, 1).rgb; }
GpuMaterial material(uint i) {
    GpuMaterial m;
    m.kaShininess = texel(materialTexels, RT_TEXELS_MATERIAL, i, 0);
    m.kdReflectivity = texel(materialTexels, RT_TEXELS_MATERIAL, i, 1);
    m.ks = texel(materialTexels, RT_TEXELS_MATERIAL, i, 2);
    return m;
}
vec4 bvh4Bounds(uint i, uint k) { return texel(bvhNodeTexels, RT_TEXELS_BVH4_NODE, i, k); }  // minX..maxZ
uvec4 bvh4Children(uint i) { return floatBitsToUint(texel(bvhNodeTexels, RT_TEXELS_BVH4_NODE, i, 6)); }
uint bvhPrimitive(uint k) { return texelFetch(bvhPrimitiveTexels, int(k)).x; }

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

// The specialized kernel sees the scene's counts and depth as constants; the
// general kernel (for measuring what specialization gains) reads them.
uint sphereCount() { return SPECIALIZED != 0 ? SPHERE_COUNT : frame.sceneCounts.x; }
uint triangleCount() { return SPECIALIZED != 0 ? TRIANGLE_COUNT : frame.sceneCounts.y; }
uint cylinderCount() { return SPECIALIZED != 0 ? CYLINDER_COUNT : frame.sceneCounts.z; }
uint lightCount() { return SPECIALIZED != 0 ? LIGHT_COUNT : frame.sceneCounts.w; }
uint maxDepth() { return SPECIALIZED != 0 ? MAX_DEPTH : frame.imageSize.z; }

// One primitive against (tMin, tMax); on a hit, fills hit with it.
bool testSphere(Ray ray, uint i, real tMin, real tMax, inout SceneHit hit) {
    vec4 cr = sphereCenterRadius(i);
    real t;
    bool found = SPHERE_METHOD == RT_SPHERE_NAIVE
                     ? intersectSphereNaive(ray, rvec3(cr.xyz), real(cr.w), tMin, tMax, t)
                     : intersectSphereStable(ray, rvec3(cr.xyz), real(cr.w), tMin, tMax, t);
    if (found) {
        hit.t = t;
        hit.kind = KIND_SPHERE;
        hit.index = i;
    }
    return found;
}

bool testTriangle(Ray ray, WatertightRay wr, uint i, real tMin, real tMax, inout SceneHit hit) {
    rvec3 v0 = rvec3(triangleVertex(i, 0).xyz);
    rvec3 v1 = rvec3(triangleVertex(i, 1).xyz);
    rvec3 v2 = rvec3(triangleVertex(i, 2).xyz);
    real t;
    rvec2 bary;
    bool found;
    if (TRIANGLE_METHOD == RT_TRIANGLE_CRAMER)
        found = intersectTriangleCramer(ray, v0, v1, v2, tMin, tMax, t, bary);
    else if (TRIANGLE_METHOD == RT_TRIANGLE_MOLLER_TRUMBORE)
        found = intersectTriangleMollerTrumbore(ray, v0, v1, v2, tMin, tMax, t, bary);
    else
        found = intersectTriangleWatertight(ray, wr, v0, v1, v2, tMin, tMax, t, bary);
    if (found) {
        hit.t = t;
        hit.kind = KIND_TRIANGLE;
        hit.index = i;
        hit.bary = bary;
    }
    return found;
}

bool testCylinder(Ray ray, uint i, real tMin, real tMax, inout SceneHit hit) {
    vec4 br = cylinderBaseRadius(i);
    vec4 tc = cylinderTopCaps(i);
    real t;
    int part;
    bool found = CYLINDER_METHOD == RT_CYLINDER_BASIC
                     ? intersectCylinderBasic(ray, rvec3(br.xyz), rvec3(tc.xyz), real(br.w), tc.w != 0.0, tMin,
                                              tMax, t, part)
                     : intersectCylinderRobust(ray, rvec3(br.xyz), rvec3(tc.xyz), real(br.w), tc.w != 0.0, tMin,
                                               tMax, t, part);
    if (found) {
        hit.t = t;
        hit.kind = KIND_CYLINDER;
        hit.index = i;
        hit.cylinderPart = part;
    }
    return found;
}

SceneHit noHit(real tMax) {
    SceneHit hit;
    hit.t = tMax;
    hit.kind = KIND_NONE;
    hit.index = 0;
    hit.cylinderPart = CYLINDER_SIDE;
    hit.bary = rvec2(0);
    return hit;
}

// Every primitive in turn: spheres, triangles, cylinders, each by index. A
// later primitive replaces the best hit only when strictly nearer, so equal
// distances go to the earlier one — the order the BVH path reproduces.
bool traceFlat(Ray ray, real tMin, real tMax, out SceneHit hit) {
    hit = noHit(tMax);
    for (uint i = 0; i < sphereCount(); ++i) testSphere(ray, i, tMin, hit.t, hit);
    if (triangleCount() > 0) {
        WatertightRay wr;
        if (TRIANGLE_METHOD == RT_TRIANGLE_WATERTIGHT) wr = makeWatertightRay(ray.dir);
        for (uint i = 0; i < triangleCount(); ++i) testTriangle(ray, wr, i, tMin, hit.t, hit);
    }
    for (uint i = 0; i < cylinderCount(); ++i) testCylinder(ray, i, tMin, hit.t, hit);
    return hit.kind != KIND_NONE;
}

// Whether anything lies in (tMin, tMax). Every primitive is tested: an early
// exit saves nothing on a device that runs lanes in lockstep unless all of
// them take it, and it keeps the loops from being unrolled.
bool occludedFlat(Ray ray, real tMin, real tMax) {
    SceneHit hit = noHit(tMax);
    for (uint i = 0; i < sphereCount(); ++i) testSphere(ray, i, tMin, tMax, hit);
    if (triangleCount() > 0) {
        WatertightRay wr;
        if (TRIANGLE_METHOD == RT_TRIANGLE_WATERTIGHT) wr = makeWatertightRay(ray.dir);
        for (uint i = 0; i < triangleCount(); ++i) testTriangle(ray, wr, i, tMin, tMax, hit);
    }
    for (uint i = 0; i < cylinderCount(); ++i) testCylinder(ray, i, tMin, tMax, hit);
    return hit.kind != KIND_NONE;
}

// The position of a primitive in traceFlat's order.
uint flatOrder(SceneHit h) { return (h.kind << RT_PRIM_KIND_SHIFT) | h.index; }

// Orders two (entry distance, link) pairs nearer first.
void orderPair(inout real dA, inout uint cA, inout real dB, inout uint cB) {
    bool swap = dB < dA;
    real d = dA;
    uint c = cA;
    dA = swap ? dB : dA;
    cA = swap ? cB : cA;
    dB = swap ? d : dB;
    cB = swap ? c : cB;
}

// Walk of the 4-wide BVH with a fixed stack: at an interior node all four
// child boxes are tested at once, the children hit are visited nearest first
// (the others pushed, farthest first), and a subtree whose box starts beyond
// the best hit is skipped. For nearest hits a candidate at exactly the best
// distance wins when it comes earlier in traceFlat's order, so both paths pick
// the same primitive whatever order the leaves come in; shadow feelers end at
// the first hit.
bool traceBvh(Ray ray, real tMin, real tMax, bool anyHit, out SceneHit hit) {
    hit = noHit(tMax);
    rvec3 invDir = safeInverseDirection(ray.dir);
    WatertightRay wr;
    if (triangleCount() > 0 && TRIANGLE_METHOD == RT_TRIANGLE_WATERTIGHT) wr = makeWatertightRay(ray.dir);

    uint stackLink[RT_BVH4_STACK_SIZE];
    real stackEnter[RT_BVH4_STACK_SIZE];
    uint stackSize = 0;
    uint link = 0;  // the root, an interior node
    while (true) {
        if ((link & RT_BVH4_LEAF) == 0) {
            rvec4 tEnter;
            bvec4 boxHit = intersectAabb4(ray.origin, invDir, rvec4(bvh4Bounds(link, 0)), rvec4(bvh4Bounds(link, 1)),
                                          rvec4(bvh4Bounds(link, 2)), rvec4(bvh4Bounds(link, 3)),
                                          rvec4(bvh4Bounds(link, 4)), rvec4(bvh4Bounds(link, 5)), tMin, hit.t, tEnter);
            uvec4 child = bvh4Children(link);
            bvec4 visit = bvec4(uvec4(boxHit) & uvec4(notEqual(child, uvec4(RT_BVH4_EMPTY))));
            // Sorting network on the entry distances, children missed last.
            real d0 = visit.x ? tEnter.x : REAL_MAX, d1 = visit.y ? tEnter.y : REAL_MAX;
            real d2 = visit.z ? tEnter.z : REAL_MAX, d3 = visit.w ? tEnter.w : REAL_MAX;
            uint c0 = child.x, c1 = child.y, c2 = child.z, c3 = child.w;
            orderPair(d0, c0, d1, c1);
            orderPair(d2, c2, d3, c3);
            orderPair(d0, c0, d2, c2);
            orderPair(d1, c1, d3, c3);
            orderPair(d1, c1, d2, c2);
            uint visits = uint(visit.x) + uint(visit.y) + uint(visit.z) + uint(visit.w);
            if (visits > 3) {
                stackLink[stackSize] = c3;
                stackEnter[stackSize] = d3;
                ++stackSize;
            }
            if (visits > 2) {
                stackLink[stackSize] = c2;
                stackEnter[stackSize] = d2;
                ++stackSize;
            }
            if (visits > 1) {
                stackLink[stackSize] = c1;
                stackEnter[stackSize] = d1;
                ++stackSize;
            }
            if (visits > 0) {
                link = c0;
                continue;
            }
        } else {
            uint first = link & RT_BVH4_FIRST_MASK;
            uint count = (link >> RT_BVH4_COUNT_SHIFT) & RT_BVH4_COUNT_MASK;
            real tLimit = nextUp(hit.t);
            for (uint k = first; k < first + count; ++k) {
                uint ref = bvhPrimitive(k);
                uint kind = ref >> RT_PRIM_KIND_SHIFT;
                uint index = ref & RT_PRIM_INDEX_MASK;
                SceneHit candidate = noHit(tLimit);
                bool found;
                // Kinds the scene lacks never occur; saying so lets the compiler drop their code.
                if (sphereCount() > 0 && kind == RT_PRIM_SPHERE)
                    found = testSphere(ray, index, tMin, tLimit, candidate);
                else if (triangleCount() > 0 && kind == RT_PRIM_TRIANGLE)
                    found = testTriangle(ray, wr, index, tMin, tLimit, candidate);
                else if (cylinderCount() > 0)
                    found = testCylinder(ray, index, tMin, tLimit, candidate);
                else
                    found = false;
                if (!found) continue;
                if (anyHit && candidate.t < tMax) {
                    hit = candidate;
                    return true;
                }
                if (candidate.t < hit.t ||
                    (hit.kind != KIND_NONE && candidate.t == hit.t && flatOrder(candidate) < flatOrder(hit))) {
                    hit = candidate;
                    tLimit = nextUp(hit.t);
                }
            }
        }
        // Pop the next subtree that can still hold a hit no farther than the best.
        bool resumed = false;
        while (stackSize > 0 && !resumed) {
            --stackSize;
            if (stackEnter[stackSize] <= hit.t * BOX_DISTANCE_MARGIN) {
                link = stackLink[stackSize];
                resumed = true;
            }
        }
        if (!resumed) break;
    }
    return hit.kind != KIND_NONE;
}

// Nearest hit in (tMin, tMax) over all primitives; occluded() only asks whether
// there is one (shadow feelers), which ends a BVH walk at the first hit.
bool traceScene(Ray ray, real tMin, real tMax, out SceneHit hit) {
    if (USE_BVH != 0) return traceBvh(ray, tMin, tMax, false, hit);
    return traceFlat(ray, tMin, tMax, hit);
}

bool occluded(Ray ray, real tMin, real tMax) {
    SceneHit hit;
    if (USE_BVH != 0) return traceBvh(ray, tMin, tMax, true, hit);
    return occludedFlat(ray, tMin, tMax);
}

struct SurfacePoint {
    SurfaceSample geometry;  // refined point, geometric normal, error bound
    vec3 shadingN;           // unit interpolated normal of smooth triangles; 0 = use the geometric one
    uint material;
};

// Point, normal and material of the nearest hit; computed once per hit, not per test.
SurfacePoint surfacePoint(Ray ray, SceneHit hit) {
    SurfacePoint s;
    s.shadingN = vec3(0.0);
    if (hit.kind == KIND_SPHERE) {
        vec4 cr = sphereCenterRadius(hit.index);
        s.material = sphereMaterial(hit.index);
        s.geometry = sphereSurface(ray, hit.t, rvec3(cr.xyz), real(cr.w));
    } else if (hit.kind == KIND_TRIANGLE) {
        uvec2 materialNormals = triangleMaterialNormals(hit.index);
        s.material = materialNormals.x;
        s.geometry = triangleSurface(ray, rvec3(triangleVertex(hit.index, 0).xyz), rvec3(triangleVertex(hit.index, 1).xyz),
                                     rvec3(triangleVertex(hit.index, 2).xyz), hit.bary);
        if (materialNormals.y != 0) {
            uint normals = materialNormals.y - 1;
            vec2 b = vec2(hit.bary);
            s.shadingN = normalize(vertexNormal(normals, 0) * (1.0 - b.x - b.y) + vertexNormal(normals, 1) * b.x +
                                   vertexNormal(normals, 2) * b.y);
        }
    } else {
        vec4 br = cylinderBaseRadius(hit.index);
        vec4 tc = cylinderTopCaps(hit.index);
        s.material = cylinderMaterial(hit.index);
        s.geometry = cylinderSurface(ray, hit.t, rvec3(br.xyz), rvec3(tc.xyz), real(br.w), hit.cylinderPart);
    }
    return s;
}

// Where the feeler towards a light at lightPosition starts. `spawn` is the
// origin itself for the offsets along the normal, which do not depend on the
// direction, and the hit point for the fixed offset, which does.
rvec3 feelerOrigin(rvec3 spawn, rvec3 lightPosition) {
    if (OFFSET_METHOD == RT_OFFSET_FIXED)
        return offsetRayFixed(spawn, normalize(lightPosition - spawn), real(frame.offsetParams.x));
    return spawn;
}

Ray feelerRay(rvec3 origin, rvec3 lightPosition) {
    Ray feeler;
    feeler.origin = origin;
    feeler.dir = lightPosition - origin;  // the light at t = 1
    return feeler;
}

// Diffuse and specular light from light li reaching p unblocked.
vec3 directLight(uint li, rvec3 p, vec3 nf, vec3 v, GpuMaterial m) {
    vec3 toLight = vec3(rvec3(lightPosition(li)) - p);
    return phongDirectTerm(nf, normalize(toLight), v, m.kdReflectivity.rgb, m.ks.rgb, m.kaShininess.w,
                           lightIntensity(li));
}

// The pixel this invocation renders, in tile coordinates. llvmpipe gives each
// of its threads one contiguous run of workgroup ids, so in id order a thread
// could get all the sky and another all the geometry (one tile for the whole
// showcase took 25 % longer than four). Workgroup rows are therefore spread
// over the tile by a stride coprime with the row count: every run of ids
// covers the whole tile.
uvec2 tilePixel() {
    uint blockRow = (gl_WorkGroupID.y * tile.rowStride) % gl_NumWorkGroups.y;
    return uvec2(gl_WorkGroupID.x, blockRow) * gl_WorkGroupSize.xy + gl_LocalInvocationID.xy;
}

void main() {
    uvec2 local = tilePixel();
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
        for (uint depth = 0; depth <= maxDepth(); ++depth) {
            SceneHit hit;
            if (!traceScene(ray, real(0), REAL_MAX, hit)) {
                color += throughput * frame.background.rgb;
                break;
            }
            SurfacePoint surface = surfacePoint(ray, hit);
            rvec3 p = surface.geometry.p;
            rvec3 pError = surface.geometry.pError;
            rvec3 n = normalize(surface.geometry.n);  // faces the incoming ray
            GpuMaterial m = material(surface.material);
            // Shading uses the smooth normal where there is one, on the viewer's side.
            vec3 nf = vec3(n);
            if (surface.shadingN != vec3(0.0))
                nf = dot(surface.shadingN, nf) >= 0.0 ? surface.shadingN : -surface.shadingN;
            vec3 v = -normalize(vec3(ray.dir));
            if (WRITE_AOVS != 0 && depth == 0) {
                float eyeDistance = float(distance(p, rvec3(frame.eye.xyz)));
                aovs[RT_AOV_VEC4S * pixelIndex + RT_AOV_NORMAL_DEPTH] = vec4(vec3(n), eyeDistance);
                aovs[RT_AOV_VEC4S * pixelIndex + RT_AOV_ALBEDO] = vec4(m.kdReflectivity.rgb, 0.0);
            }

            vec3 localColor = ambientTerm(m.kaShininess.rgb, frame.ambient.rgb);
            // Offsets along the normal do not depend on the feeler's direction:
            // one origin serves every light. The fixed offset starts from p.
            rvec3 spawn = OFFSET_METHOD == RT_OFFSET_FIXED
                              ? p
                              : offsetRay(OFFSET_METHOD, p, pError, n, n, real(frame.offsetParams.x));
            for (uint li = 0; li < lightCount(); ++li) {
                // A guarded body rather than `continue`, so the loop unrolls.
                rvec3 light = rvec3(lightPosition(li));
                if (dot(n, light - p) > real(0)) {
                    ++shadowRays;
                    if (!occluded(feelerRay(feelerOrigin(spawn, light), light), real(0), real(1)))
                        localColor += directLight(li, p, nf, v, m);
                }
            }
            color += throughput * localColor;

            float reflectivity = m.kdReflectivity.w;
            if (depth == maxDepth() || !(reflectivity > 0.0)) break;
            throughput *= reflectivity;
            rvec3 r = reflectedDirection(ray.dir, n, rvec3(nf));
            ray.origin = offsetRay(OFFSET_METHOD, p, pError, n, r, real(frame.offsetParams.x));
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
