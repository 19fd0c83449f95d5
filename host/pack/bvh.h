// A bounding volume hierarchy over every primitive of a scene, built on the
// host with the binned surface area heuristic and flattened depth-first into
// the node array the kernel traverses.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "bounds.h"
#include "host_device.h"
#include "scene.h"

namespace rt {

// Conservative bounds of each primitive kind: exactBounds (bounds.h) rounded
// outwards, so a float box test never misses what the exact box holds.
Aabb bounds(const Sphere& s);
Aabb bounds(const Triangle& t);
Aabb bounds(const Cylinder& c);

// The binary BVH as the builder makes it, flattened depth-first (an interior
// node's first child is the next node); the kernel walks the 4-wide tree collapsed
// from it (bvh_wide.h). Host only.
struct BvhNode {
    gpu::vec4 boundsMin;     // xyz; w unused
    gpu::vec4 boundsMax;     // xyz; w unused
    uint32_t childOrFirst;  // interior: index of the second child; leaf: first entry in the primitive list
    uint32_t count;         // 0: interior node; else primitives in the leaf
    uint32_t pad0;
    uint32_t pad1;
};

struct Bvh {
    std::vector<BvhNode> nodes;  // nodes[0] is the root; empty when the scene has no primitives
    std::vector<uint32_t> primitives;    // RT_PRIM_* kind << RT_PRIM_KIND_SHIFT | index, leaf order
    uint32_t depth = 0;                  // longest root-to-leaf path, in nodes
};

struct BvhOptions {
    uint32_t maxLeafSize = 4;
    uint32_t bins = 16;    // 2 to 64
    unsigned threads = 0;  // 0 = one per hardware thread; the tree is the same for any count
};

// Up to this many primitives the renderer's tree splits leaves down to
// kFineLeafSize (bvhOptionsFor). Each pass of the kernel's walk tests one leaf
// entry beside one interior step, so finer leaves cost the walk little: height
// fields of 131 k and 250 k triangles render in 0.83-0.92 of the time, spheres
// and the knot in 0.97-1.01. But the build takes a third to a half longer:
// 0.19 s more at 1 M triangles, more than the render gains there; up to this
// size, at most about 0.05 s more (docs/bench/attempts.md).
constexpr size_t kFineLeafPrimitives = size_t(1) << 18;
constexpr uint32_t kFineLeafSize = 2;

// The options the renderer builds a tree of `primitives` with.
BvhOptions bvhOptionsFor(size_t primitives);

// Wald, "On fast Construction of SAH-based Bounding Volume Hierarchies"
// (IEEE RT 2007): binned SAH over primitive centroids. The top levels are
// split on one thread, the subtrees below them built in parallel, and the
// result laid out as one depth-first recursion would have.
Bvh buildBvh(const Scene& scene, const BvhOptions& options = {});
// The same tree over packed primitives, the floats the kernel reads: for
// primitives packed from a scene's, the tree buildBvh(scene) gives.
Bvh buildBvh(std::span<const gpu::GpuSphere> spheres, std::span<const gpu::GpuTriangle> triangles,
             std::span<const gpu::GpuCylinder> cylinders, const BvhOptions& options = {});

}  // namespace rt
