// The 4-wide BVH the kernel walks, collapsed from the binary BVH: each wide
// node holds the (up to) four grandchildren of a binary node, so every wide
// level replaces exactly two binary levels and the depth bound of the binary
// builder halves (the kernel's stack: RT_BVH4_STACK_SIZE).
#pragma once

#include <cstdint>
#include <vector>

#include "bvh.h"
#include "host_device.h"

namespace rt {

// A node of the 4-wide BVH, collapsed from the binary one
// (Wald, Benthin, Boulos, "Getting Rid of Packets", RT 2008; Embree's BVH4):
// the four child boxes side by side, so a lane tests all four with vec4
// arithmetic and a walk takes about half the steps of the binary tree's.
// The kernel reads it quantized (GpuBvh4QuantizedNode).
struct Bvh4Node {
    gpu::vec4 minX;  // component c: child c's box
    gpu::vec4 minY;
    gpu::vec4 minZ;
    gpu::vec4 maxX;
    gpu::vec4 maxY;
    gpu::vec4 maxZ;
    gpu::uvec4 child;  // component c: RT_BVH4_* link of child c
};

struct Bvh4 {
    std::vector<Bvh4Node> nodes;  // nodes[0] is the root; empty when the binary tree is
    uint32_t depth = 0;                   // longest root-to-leaf path, in wide nodes
};

// `binary` is flattened depth-first (first child next, second at childOrFirst)
// and refers to leaves by ranges of the primitive list, which the wide tree
// keeps as they are.
Bvh4 collapseToBvh4(const std::vector<BvhNode>& binary);

// The same nodes with 8-bit planes (GpuBvh4QuantizedNode): each decoded box
// contains the child's box, links unchanged.
std::vector<gpu::GpuBvh4QuantizedNode> quantizeBvh4(const std::vector<Bvh4Node>& nodes);

}  // namespace rt
