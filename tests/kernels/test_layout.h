// Layouts of the shader unit-test kernels, shared by tests/kernels/*.comp and
// the C++ tests (same rules as shaders/host_device.h).
#ifndef RT_TEST_LAYOUT_H
#define RT_TEST_LAYOUT_H

#ifdef __cplusplus
#include "host_device.h"
namespace rt::gpu {
#endif

#define TEST_KIND_SPHERE 0
#define TEST_KIND_TRIANGLE 1
#define TEST_KIND_CYLINDER 2
#define TEST_KIND_OFFSET 3

#define TEST_BINDING_QUERIES 0
#define TEST_BINDING_RESULTS 1

// One intersection (or offset) query; which fields matter depends on kind.
struct TestQuery {
    vec4 origin;  // ray origin xyz, w tMin; offset: hit point p
    vec4 dir;     // ray direction xyz, w tMax; offset: unit normal n
    vec4 a;       // sphere centre+radius | triangle v0 | cylinder base+radius | offset: new direction w, w epsilon
    vec4 b;       // triangle v1 | cylinder top, w 1 = caps
    vec4 c;       // triangle v2
    uvec4 select; // x TEST_KIND_*, y method (RT_TRIANGLE_* / RT_SPHERE_* / RT_CYLINDER_* / RT_OFFSET_*)
};

struct TestResult {
    vec4 hit;     // x t, y b1 (triangle) or RT_CYLINDER_PART_* (cylinder), z b2, w 1 = hit, 0 = miss
    vec4 normal;  // unit geometric normal at the hit, unoriented | offset: new origin xyz
};

#ifdef __cplusplus
}  // namespace rt::gpu
#endif

#endif
