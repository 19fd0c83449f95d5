// Nearest hits and occlusion over a whole scene: the loop over every primitive,
// the 4-wide BVH walk, and the surface point of the hit found.
//
// The scene is the including kernel's: before including this file it defines
// the accessors declared below and the constants SPHERE_METHOD,
// TRIANGLE_METHOD, CYLINDER_METHOD (RT_*_ method values) and USE_BVH (1: walk
// the BVH, 0: loop over every primitive). In the renderer these are
// specialization constants and texel fetches; a test kernel may back them
// with anything.
#ifndef RT_TRACE_GLSL
#define RT_TRACE_GLSL
#include "../host_device.h"
#include "real.glsl"
#include "ray.glsl"
#include "intersect_sphere.glsl"
#include "intersect_triangle.glsl"
#include "intersect_cylinder.glsl"
#include "intersect_box.glsl"
#include "surface.glsl"

uint sphereCount();
uint triangleCount();
uint cylinderCount();
vec4 sphereCenterRadius(uint i);
uint sphereMaterial(uint i);
vec4 triangleVertex(uint i, uint k);
uvec2 triangleMaterialNormals(uint i);  // material, 1 + vertex-normal index (0: flat)
vec4 cylinderBaseRadius(uint i);
vec4 cylinderTopCaps(uint i);           // xyz top, w 1 = caps
uint cylinderMaterial(uint i);
vec3 vertexNormal(uint i, uint k);
vec4 bvh4Texel(uint i, uint k);         // texel k of GpuBvh4QuantizedNode i
vec4 bvhLeafEntry(uint k, uint t);      // texel t of GpuBvhLeafEntry k

struct SceneHit {
    real t;
    uint kind;  // RT_PRIM_*; RT_PRIM_NONE for a miss
    uint index;
    int cylinderPart;
    rvec2 bary;  // triangles: weights of v1, v2
};

SceneHit noHit(real tMax) {
    SceneHit hit;
    hit.t = tMax;
    hit.kind = RT_PRIM_NONE;
    hit.index = 0;
    hit.cylinderPart = CYLINDER_SIDE;
    hit.bary = rvec2(0);
    return hit;
}

// One primitive against (tMin, tMax), from its geometry (fetched by the
// caller: from its own array, or from a BVH leaf entry); on a hit, fills hit.
bool testSphereAt(Ray ray, vec4 cr, uint i, real tMin, real tMax, inout SceneHit hit) {
    real t;
    bool found = intersectSphere(SPHERE_METHOD, ray, rvec3(cr.xyz), real(cr.w), tMin, tMax, t);
    if (found) {
        hit.t = t;
        hit.kind = RT_PRIM_SPHERE;
        hit.index = i;
    }
    return found;
}

bool testTriangleAt(Ray ray, WatertightRay wr, vec4 v0, vec4 v1, vec4 v2, uint i, real tMin, real tMax,
                    inout SceneHit hit) {
    real t;
    rvec2 bary;
    bool found = intersectTriangle(TRIANGLE_METHOD, ray, wr, rvec3(v0.xyz), rvec3(v1.xyz), rvec3(v2.xyz), tMin, tMax, t,
                                   bary);
    // The watertight test skips zero-area triangles by the host's verdict (v0.w).
#if RT_REAL_DOUBLE
    const uint zeroArea = RT_TRIANGLE_ZERO_AREA_F64;
#else
    const uint zeroArea = RT_TRIANGLE_ZERO_AREA_F32;
#endif
    if (TRIANGLE_METHOD == RT_TRIANGLE_WATERTIGHT) found = found && (uint(v0.w) & zeroArea) == 0u;
    if (found) {
        hit.t = t;
        hit.kind = RT_PRIM_TRIANGLE;
        hit.index = i;
        hit.bary = bary;
    }
    return found;
}

bool testCylinderAt(Ray ray, vec4 br, vec4 tc, uint i, real tMin, real tMax, inout SceneHit hit) {
    real t;
    int part;
    bool found = intersectCylinder(CYLINDER_METHOD, ray, rvec3(br.xyz), rvec3(tc.xyz), real(br.w), tc.w != 0.0, tMin,
                                   tMax, t, part);
    if (found) {
        hit.t = t;
        hit.kind = RT_PRIM_CYLINDER;
        hit.index = i;
        hit.cylinderPart = part;
    }
    return found;
}

bool testSphere(Ray ray, uint i, real tMin, real tMax, inout SceneHit hit) {
    return testSphereAt(ray, sphereCenterRadius(i), i, tMin, tMax, hit);
}

bool testTriangle(Ray ray, WatertightRay wr, uint i, real tMin, real tMax, inout SceneHit hit) {
    return testTriangleAt(ray, wr, triangleVertex(i, 0), triangleVertex(i, 1), triangleVertex(i, 2), i, tMin, tMax, hit);
}

bool testCylinder(Ray ray, uint i, real tMin, real tMax, inout SceneHit hit) {
    return testCylinderAt(ray, cylinderBaseRadius(i), cylinderTopCaps(i), i, tMin, tMax, hit);
}

WatertightRay watertightRayFor(Ray ray) {
    WatertightRay wr;
    if (triangleCount() > 0 && TRIANGLE_METHOD == RT_TRIANGLE_WATERTIGHT) wr = makeWatertightRay(ray.dir);
    return wr;
}

// Every primitive in turn: spheres, triangles, cylinders, each by index. A
// later primitive replaces the best hit only when strictly nearer, so equal
// distances go to the earlier one — the order the BVH path reproduces.
bool traceFlat(Ray ray, real tMin, real tMax, out SceneHit hit) {
    hit = noHit(tMax);
    for (uint i = 0; i < sphereCount(); ++i) testSphere(ray, i, tMin, hit.t, hit);
    if (triangleCount() > 0) {
        WatertightRay wr = watertightRayFor(ray);
        for (uint i = 0; i < triangleCount(); ++i) testTriangle(ray, wr, i, tMin, hit.t, hit);
    }
    for (uint i = 0; i < cylinderCount(); ++i) testCylinder(ray, i, tMin, hit.t, hit);
    return hit.kind != RT_PRIM_NONE;
}

// Whether anything lies in (tMin, tMax). Every primitive is tested: an early
// exit saves nothing on a device that runs lanes in lockstep unless all of
// them take it, and it keeps the loops from being unrolled.
bool occludedFlat(Ray ray, real tMin, real tMax) {
    SceneHit hit = noHit(tMax);
    for (uint i = 0; i < sphereCount(); ++i) testSphere(ray, i, tMin, tMax, hit);
    if (triangleCount() > 0) {
        WatertightRay wr = watertightRayFor(ray);
        for (uint i = 0; i < triangleCount(); ++i) testTriangle(ray, wr, i, tMin, tMax, hit);
    }
    for (uint i = 0; i < cylinderCount(); ++i) testCylinder(ray, i, tMin, tMax, hit);
    return hit.kind != RT_PRIM_NONE;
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

// The four children's planes of one quantized plane word (GpuBvh4QuantizedNode).
vec4 decodePlane(uint codes, float origin, float scale) {
    return origin + vec4((uvec4(codes) >> uvec4(0, 8, 16, 24)) & 0xFFu) * scale;
}

// Walk of the 4-wide BVH with a fixed stack: at an interior node all four
// child boxes are tested at once, the children hit are visited nearest first
// (the others pushed, farthest first), and a subtree whose box starts beyond
// the best hit is skipped. For nearest hits a candidate at exactly the best
// distance wins when it comes earlier in traceFlat's order, so both paths pick
// the same primitive whatever order the leaves come in; shadow feelers end at
// the first hit.
//
// A device that runs lanes in lockstep pays for every part of the loop's body
// on every pass, whatever each lane needs. So each pass does one interior step
// and one primitive test side by side: a leaf the walk reaches is set aside
// as the pending leaf, tested one entry a pass while the walk goes on to the
// next subtree (a lane stops walking only while a second leaf waits). The hit
// is the same in any order; only culling by the best distance comes a little
// later. On lavapipe this took a fifth off mesh renders (docs/bench/attempts.md).
bool traceBvh(Ray ray, real tMin, real tMax, bool anyHit, out SceneHit hit) {
    hit = noHit(tMax);
    rvec3 invDir = safeInverseDirection(ray.dir);
    WatertightRay wr = watertightRayFor(ray);

    uint stackLink[RT_BVH4_STACK_SIZE];
    real stackEnter[RT_BVH4_STACK_SIZE];
    uint stackSize = 0;
    uint link = 0;  // the walk's next node: the root, an interior node
    bool walking = true;  // link holds a node still to visit
    uint leafNext = 0, leafEnd = 0;  // the pending leaf's entries not yet tested
    while (true) {
        if (walking && (link & RT_BVH4_LEAF) == 0) {
            vec4 originScaleX = bvh4Texel(link, 0);
            uvec4 planesMin = floatBitsToUint(bvh4Texel(link, 1));
            uvec4 planesMax = floatBitsToUint(bvh4Texel(link, 2));
            uvec4 child = floatBitsToUint(bvh4Texel(link, 3));
            vec3 origin = originScaleX.xyz;
            vec3 scale = vec3(originScaleX.w, uintBitsToFloat(planesMax.z), uintBitsToFloat(planesMax.w));
            rvec4 tEnter;
            bvec4 boxHit = intersectAabb4(
                ray.origin, invDir, rvec4(decodePlane(planesMin.x, origin.x, scale.x)),
                rvec4(decodePlane(planesMin.y, origin.y, scale.y)), rvec4(decodePlane(planesMin.z, origin.z, scale.z)),
                rvec4(decodePlane(planesMin.w, origin.x, scale.x)), rvec4(decodePlane(planesMax.x, origin.y, scale.y)),
                rvec4(decodePlane(planesMax.y, origin.z, scale.z)), tMin, hit.t, tEnter);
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
            // Three blocks written out rather than a loop, so the code stays straight-line.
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
            link = c0;
            walking = visits > 0;
        }
        // A leaf reached becomes the pending one once the last is done.
        if (walking && (link & RT_BVH4_LEAF) != 0 && leafNext == leafEnd) {
            leafNext = link & RT_BVH4_FIRST_MASK;
            leafEnd = leafNext + ((link >> RT_BVH4_COUNT_SHIFT) & RT_BVH4_COUNT_MASK);
            walking = false;
        }
        if (leafNext < leafEnd) {
            // The entry holds the primitive itself: no fetch waits on an index.
            uint k = leafNext++;
            real tLimit = nextUp(hit.t);
            vec4 c = bvhLeafEntry(k, 2);
            vec4 a = bvhLeafEntry(k, 0);
            vec4 b = triangleCount() > 0 || cylinderCount() > 0 ? bvhLeafEntry(k, 1) : vec4(0.0);
            uint ref = floatBitsToUint(c.w);
            uint kind = ref >> RT_PRIM_KIND_SHIFT;
            uint index = ref & RT_PRIM_INDEX_MASK;
            SceneHit candidate = noHit(tLimit);
            bool found;
            // Kinds the scene lacks never occur; saying so lets the compiler drop their code.
            if (sphereCount() > 0 && kind == RT_PRIM_SPHERE)
                found = testSphereAt(ray, a, index, tMin, tLimit, candidate);
            else if (triangleCount() > 0 && kind == RT_PRIM_TRIANGLE)
                found = testTriangleAt(ray, wr, a, b, c, index, tMin, tLimit, candidate);
            else if (cylinderCount() > 0)
                found = testCylinderAt(ray, a, b, index, tMin, tLimit, candidate);
            else
                found = false;
            if (found) {
                if (anyHit && candidate.t < tMax) {
                    hit = candidate;
                    return true;
                }
                if (candidate.t < hit.t ||
                    (hit.kind != RT_PRIM_NONE && candidate.t == hit.t && flatOrder(candidate) < flatOrder(hit)))
                    hit = candidate;
            }
        }
        if (!walking) {
            // Pop the next subtree that can still hold a hit no farther than the best.
            while (stackSize > 0 && !walking) {
                --stackSize;
                if (stackEnter[stackSize] <= hit.t * BOX_DISTANCE_MARGIN) {
                    link = stackLink[stackSize];
                    walking = true;
                }
            }
            if (!walking && leafNext == leafEnd) break;
        }
    }
    return hit.kind != RT_PRIM_NONE;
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
    SurfaceSample geometry;  // refined point, geometric normal facing the ray, error bound, side
    vec3 shadingN;           // unit interpolated normal of smooth triangles; 0 = use the geometric one
    uint material;
};

// Point, normal and material of the nearest hit; computed once per hit, not per test.
SurfacePoint surfacePoint(Ray ray, SceneHit hit) {
    SurfacePoint s;
    s.shadingN = vec3(0.0);
    if (hit.kind == RT_PRIM_SPHERE) {
        vec4 cr = sphereCenterRadius(hit.index);
        s.material = sphereMaterial(hit.index);
        s.geometry = sphereSurface(ray, hit.t, rvec3(cr.xyz), real(cr.w));
    } else if (hit.kind == RT_PRIM_TRIANGLE) {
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

#endif
