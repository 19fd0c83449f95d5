// The one source of truth for everything C++ and GLSL share: struct layouts
// (std430, vec4/scalar members only), binding numbers, specialization constant
// ids and enum values. Included by shaders/*.comp and by host/pack.
#ifndef RT_HOST_DEVICE_H
#define RT_HOST_DEVICE_H

#ifdef __cplusplus
#include <cstdint>
#include <glm/vec4.hpp>
#include <glm/vec2.hpp>
namespace rt::gpu {
using vec4 = glm::vec4;
using uvec4 = glm::uvec4;
using uvec2 = glm::uvec2;
using uint = uint32_t;
#endif

// Descriptor set 0 bindings of the render kernel. The scene arrays are read
// as uniform texel buffers: RGBA32F texels, one per vec4 member of the std430
// struct (RT_TEXELS_* per element; uint members read back with
// floatBitsToUint). lavapipe (Mesa 22.3)
// reads a storage buffer lane by lane with a bounds check per lane; a texel
// fetch is a gather: the BVH path renders 1.5x faster (docs/bench/ablation.md).
#define RT_BINDING_FRAME 0      // uniform FrameParams
#define RT_BINDING_SPHERES 1    // texels of GpuSphere[]
#define RT_BINDING_TRIANGLES 2  // texels of GpuTriangle[]
#define RT_BINDING_CYLINDERS 3  // texels of GpuCylinder[]
#define RT_BINDING_MATERIALS 4  // texels of GpuMaterial[]
#define RT_BINDING_LIGHTS 5     // texels of GpuLight[]
#define RT_BINDING_OUTPUT 6     // writeonly vec4[] (linear RGBA, one tile)
#define RT_BINDING_COUNTERS 7   // RayCounters (atomics, only when counting)
#define RT_BINDING_BVH_NODES 8  // texels of GpuBvh4QuantizedNode[] (one dummy node without a BVH)
#define RT_BINDING_BVH_PRIMS 9  // texels of GpuBvhLeafEntry[]: the leaves' primitives, in leaf order
#define RT_BINDING_NORMALS 10   // texels of GpuVertexNormals[] of smooth-shaded triangles
#define RT_BINDING_AOVS 11      // writeonly vec4[RT_AOV_VEC4S * tile pixels], only when writing AOVs
#define RT_BINDING_PIXEL_LIST 12  // readonly uint[]: y * width + x of each pixel a listed pass renders
#define RT_BINDING_COUNT 13

// Texels per element of each scene array (its size / 16 bytes).
#define RT_TEXELS_SPHERE 2
#define RT_TEXELS_TRIANGLE 4
#define RT_TEXELS_CYLINDER 3
#define RT_TEXELS_MATERIAL 4
#define RT_TEXELS_LIGHT 2
#define RT_TEXELS_BVH4_QUANTIZED_NODE 4
#define RT_TEXELS_BVH_LEAF_ENTRY 3
#define RT_TEXELS_VERTEX_NORMALS 3

// Specialization constant ids. The host derives every value from the scene,
// so each scene gets a kernel that contains only what it uses.
#define RT_SPEC_SPHERE_COUNT 0
#define RT_SPEC_TRIANGLE_COUNT 1
#define RT_SPEC_CYLINDER_COUNT 2
#define RT_SPEC_LIGHT_COUNT 3
#define RT_SPEC_MAX_DEPTH 4        // 0 also when no material reflects
#define RT_SPEC_TRIANGLE_METHOD 5  // RT_TRIANGLE_*
#define RT_SPEC_SPHERE_METHOD 6    // RT_SPHERE_*
#define RT_SPEC_CYLINDER_METHOD 7  // RT_CYLINDER_*
#define RT_SPEC_OFFSET_METHOD 8    // RT_OFFSET_*
#define RT_SPEC_COUNT_RAYS 9       // 1: accumulate RayCounters
#define RT_SPEC_USE_BVH 10         // 1: traverse the BVH, 0: loop over every primitive
#define RT_SPEC_SPECIALIZED 11     // 0: the general kernel, counts and depth read from FrameParams
#define RT_SPEC_WRITE_AOVS 12      // 1: write the primary hit's AOVs to RT_BINDING_AOVS
#define RT_SPEC_TRANSPARENT 13     // 1: a material transmits: the ray tree is walked with a stack
#define RT_SPEC_SAMPLES 14         // N: each pixel is the mean of N x N camera rays
#define RT_SPEC_LISTED 15          // 1: invocation k renders pixel k of RT_BINDING_PIXEL_LIST
#define RT_SPEC_PRUNE_BY_WEIGHT 16 // 1: render.min_weight > 0, children below it are not traced
#define RT_SPEC_COUNT_PROGRESS 17  // 1: count finished invocations, for a progress bar within a tile

#define RT_SPEC_COUNT 18

// Method enum values; rt::TriangleMethod etc. in host/scene/scene.h use the same numbers.
#define RT_TRIANGLE_CRAMER 0
#define RT_TRIANGLE_MOLLER_TRUMBORE 1
#define RT_TRIANGLE_WATERTIGHT 2
#define RT_SPHERE_NAIVE 0
#define RT_SPHERE_STABLE 1
#define RT_CYLINDER_BASIC 0
#define RT_CYLINDER_ROBUST 1
#define RT_OFFSET_FIXED 0
#define RT_OFFSET_NORMAL 1
#define RT_OFFSET_SCALED 2
#define RT_OFFSET_WACHTER_BINDER 3
#define RT_OFFSET_ERROR_BOUNDS 4

// The part of a cylinder a hit lies on.
#define RT_CYLINDER_PART_SIDE 0
#define RT_CYLINDER_PART_BASE_CAP 1
#define RT_CYLINDER_PART_TOP_CAP 2

// Primitive kinds, in the order the flat loop tests them. BVH leaves hold
// references with the kind in the top bits and the index below.
#define RT_PRIM_SPHERE 0u
#define RT_PRIM_TRIANGLE 1u
#define RT_PRIM_CYLINDER 2u
#define RT_PRIM_NONE 3u  // the kind of a miss
#define RT_PRIM_KIND_SHIFT 30
#define RT_PRIM_INDEX_MASK 0x3FFFFFFFu

// Entries of the kernel's BVH traversal stack; the builder bounds the binary
// tree's depth below RT_BVH_STACK_SIZE, so the 4-wide tree made from it is at
// most half as deep and pushes at most 3 entries per level.
#define RT_BVH_STACK_SIZE 64
#define RT_BVH4_STACK_SIZE (3 * RT_BVH_STACK_SIZE / 2 + 3)

// The deepest ray tree a scene may ask for (rt::kMaxReflectionDepth, checked
// against this in host/pack), and the pending rays the kernel's ray-tree stack
// holds: a depth-first walk leaves at most one sibling per level plus the two
// children of the deepest node.
#define RT_MAX_DEPTH_LIMIT 64
#define RT_RAY_STACK_SIZE (RT_MAX_DEPTH_LIMIT + 1)

// A child link of a 4-wide BVH node (Bvh4Node, GpuBvh4QuantizedNode): an
// interior node's index, or a leaf, or nothing.
#define RT_BVH4_LEAF 0x80000000u         // set: a leaf of count primitive entries from first
#define RT_BVH4_COUNT_SHIFT 26           // leaf: count in bits 26..30 (at most 31)
#define RT_BVH4_COUNT_MASK 0x1Fu
#define RT_BVH4_FIRST_MASK 0x03FFFFFFu   // leaf: first entry of the primitive list
#define RT_BVH4_EMPTY 0xFFFFFFFFu        // no child in this slot

// 8x8 suits lavapipe's 8-wide SIMD and keeps neighbouring rays coherent.
#define RT_WORKGROUP_X 8
#define RT_WORKGROUP_Y 8

struct GpuSphere {
    vec4 centerRadius;  // xyz centre, w radius
    uint material;
    uint pad0;
    uint pad1;
    uint pad2;
};

// GpuTriangle v0.w: the host's verdict (host/scene/zero_area.h) that the
// triangle has no interior in the float32 / float64 kernel's arithmetic, so
// the kernel skips it without computing its edge cross product.
#define RT_TRIANGLE_ZERO_AREA_F32 1u
#define RT_TRIANGLE_ZERO_AREA_F64 2u

struct GpuTriangle {
    vec4 v0;  // xyz; w RT_TRIANGLE_ZERO_AREA_* flags, as a float
    vec4 v1;
    vec4 v2;
    uint material;
    uint normals;  // 1 + index into the GpuVertexNormals array; 0 = flat (geometric normal)
    uint pad1;
    uint pad2;
};

struct GpuVertexNormals {
    vec4 n0;  // xyz unit normal at v0
    vec4 n1;
    vec4 n2;
};

struct GpuCylinder {
    vec4 baseRadius;  // xyz base centre, w radius
    vec4 topCaps;     // xyz top centre, w 1 = closed by flat caps, 0 = open
    uint material;
    uint pad0;
    uint pad1;
    uint pad2;
};

struct GpuMaterial {
    vec4 kaShininess;     // rgb ka, w shininess
    vec4 kdReflectivity;  // rgb kd, w reflectivity
    vec4 ks;              // rgb ks, w unused
    vec4 transmission;    // x transparency kt, y index of refraction; zw unused
};



// The 4-wide BVH node the kernel walks (Bvh4Node of host/pack/bvh_wide.h),
// its child boxes stored in 8 bits a plane
// (Ylitie, Karras & Laine, "Efficient Incoherent Ray Traversal on GPUs
// Through Compressed Wide BVHs", HPG 2017): four texel fetches a node instead
// of seven. A plane decodes as origin + q * scale, with scale a power of two so
// that q * scale is exact and the sum rounds once, alike on host and device;
// the host picks each q so the decoded box contains the child's box.
struct GpuBvh4QuantizedNode {
    vec4 originScaleX;  // xyz the node's box minimum, w the x scale
    uvec4 planesMin;    // x, y, z: minX, minY, minZ codes of children 0..3 (child c in bits 8c..8c+7); w maxX
    uvec4 planesMax;    // x maxY, y maxZ codes; z, w the y and z scales (float bits)
    uvec4 child;        // component c: RT_BVH4_* link of child c
};

// One entry of a BVH leaf: a copy of its primitive's geometry, so that a leaf
// test fetches it in place instead of through an index. c.w holds the
// primitive's reference (RT_PRIM_* << RT_PRIM_KIND_SHIFT | index) as float bits.
//   sphere:   a centre + radius (GpuSphere.centerRadius)
//   triangle: a, b, c.xyz the vertices (a.w the zero-area flags, as GpuTriangle)
//   cylinder: a base + radius, b top + caps (as GpuCylinder)
struct GpuBvhLeafEntry {
    vec4 a;
    vec4 b;
    vec4 c;
};

struct GpuLight {
    vec4 position;   // xyz; w unused
    vec4 intensity;  // rgb; w unused
};

// Per-frame values that stay constant over all tiles.
struct FrameParams {
    vec4 eye;          // xyz camera position
    vec4 forward;      // xyz unit view direction
    vec4 rightScaled;  // right * tan(fov/2) * width/height
    vec4 upScaled;     // up' * tan(fov/2)
    vec4 background;   // rgb colour of rays that hit nothing
    vec4 ambient;      // rgb I_a
    vec4 offsetParams; // x epsilon of the fixed/normal/scaled ray offsets; yzw unused
    vec4 treeParams;   // x min_weight: no child ray whose path weight is below it; yzw unused
    uvec4 imageSize;   // x width, y height of the full image; zw unused
    uvec4 treeDepth;   // x max depth of the ray tree (general kernel); y 0, the BVH check's loop bound; zw unused
    uvec4 sceneCounts; // spheres, triangles, cylinders, lights (general kernel)
};

// Push constants: the tile this dispatch covers, in full-image pixels.
struct TileParams {
    uvec2 origin;
    uvec2 size;
    uint rowStride;  // workgroup row y renders block row (y * rowStride) % rows; coprime with rows
    uint pad0;
    uint pad1;
    uint pad2;
};

// Rays traced, by kind; only written when RT_SPEC_COUNT_RAYS is 1. Each count
// is 64-bit: the low word, and the high word the kernel carries into.
struct RayCounters {
    uint primary;
    uint shadow;
    uint reflection;
    uint refraction;
    uint primaryHigh;
    uint shadowHigh;
    uint reflectionHigh;
    uint refractionHigh;
    uint truncated;  // invocations whose loops the device cut short (llvmpipe's limit); always written
    uint finished;   // invocations done so far, read while the tile renders (RT_SPEC_COUNT_PROGRESS)
    uint pad1;
    uint pad2;
};

// Arbitrary output variables of the primary hit, RT_AOV_VEC4S vec4 per pixel:
// [0] = (unit geometric normal facing the eye, Euclidean eye distance),
// [1] = (albedo kd, 0). All zero where the primary ray hits nothing.
#define RT_AOV_VEC4S 2
#define RT_AOV_NORMAL_DEPTH 0
#define RT_AOV_ALBEDO 1

#ifdef __cplusplus
}  // namespace rt::gpu
#endif

#endif  // RT_HOST_DEVICE_H
