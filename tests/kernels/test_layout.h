// Layouts of the shader unit-test kernels, shared by tests/kernels/*.comp and
// the C++ tests (same rules as shaders/host_device.h).
#ifndef RT_TEST_LAYOUT_H
#define RT_TEST_LAYOUT_H

#ifdef __cplusplus
#include "host_device.h"
namespace rt::gpu {
#endif

// select.x of a query: a primitive kind (RT_PRIM_SPHERE, _TRIANGLE, _CYLINDER)
// or an offset query.
#define TEST_QUERY_OFFSET 4u

#define TEST_BINDING_QUERIES 0
#define TEST_BINDING_RESULTS 1

// One intersection (or offset) query; which fields matter depends on kind.
struct TestQuery {
    vec4 origin;  // ray origin xyz, w tMin; offset: hit point p
    vec4 dir;     // ray direction xyz, w tMax; offset: unit normal n
    vec4 a;       // sphere centre+radius | triangle v0 | cylinder base+radius | offset: new direction w, w epsilon
    vec4 b;       // triangle v1 | cylinder top, w 1 = caps | offset: error bound of p
    vec4 c;       // triangle v2
    uvec4 select; // x RT_PRIM_* or TEST_QUERY_OFFSET, y method (RT_TRIANGLE_* / RT_SPHERE_* / RT_CYLINDER_* / RT_OFFSET_*)
};

struct TestResult {
    vec4 hit;     // x t, y b1 (triangle) or RT_CYLINDER_PART_* (cylinder), z b2, w 1 = hit, 0 = miss
    vec4 normal;  // unit geometric normal at the hit, unoriented | offset: new origin xyz
};

// The spawn kernel (spawn_test.comp): a primary ray hits one primitive, the hit
// is refined and offset exactly as the renderer does it, and the spawned
// secondary ray is traced against that primitive and an optional occluder.
#define SPAWN_SECONDARY_SHADOW 0      // towards a point light, t in (0, 1)
#define SPAWN_SECONDARY_REFLECTION 1  // mirror direction, t in (0, inf)
#define SPAWN_SECONDARY_REFRACTION 2  // refracted through the surface (ior in light.w), t in (0, inf)

struct SpawnQuery {
    vec4 origin;    // primary ray origin xyz, w epsilon of the fixed/normal/scaled offsets
    vec4 dir;       // primary ray direction xyz
    vec4 a;         // sphere centre+radius | triangle v0 | cylinder base+radius
    vec4 b;         // triangle v1 | cylinder top, w 1 = caps
    vec4 c;         // triangle v2
    vec4 light;     // shadow rays: light position xyz; refraction: w index of refraction
    vec4 occluder0; // occluder triangle (used when select.z = 1)
    vec4 occluder1;
    vec4 occluder2;
    uvec4 select;   // x RT_PRIM_SPHERE/TRIANGLE/CYLINDER, y RT_OFFSET_*, z 1 = occluder, w SPAWN_SECONDARY_*
};

struct SpawnResult {
    vec4 point;        // refined hit point xyz, w 1 = spawned, 2 = hit but light below the horizon, 0 = miss
    vec4 normal;       // unit normal facing the primary ray xyz, w 1 = the secondary ray hit its own primitive
    vec4 spawnOrigin;  // offset origin xyz, w t of that own hit
    vec4 spawnDir;     // secondary direction xyz, w 1 = the secondary ray hit the occluder
};

#ifdef __cplusplus
}  // namespace rt::gpu
#endif

#endif
