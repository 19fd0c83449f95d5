// The 4-wide BVH the kernel walks, collapsed from the binary BVH: each wide
// node holds the (up to) four grandchildren of a binary node, so every wide
// level replaces exactly two binary levels and the depth bound of the binary
// builder halves (the kernel's stack: RT_BVH4_STACK_SIZE).
#pragma once

#include <cstdint>
#include <vector>

#include "host_device.h"

namespace rt {

struct Bvh4 {
    std::vector<gpu::GpuBvh4Node> nodes;  // nodes[0] is the root; empty when the binary tree is
    uint32_t depth = 0;                   // longest root-to-leaf path, in wide nodes
};

// `binary` is flattened depth-first (first child next, second at childOrFirst)
// and refers to leaves by ranges of the primitive list, which the wide tree
// keeps as they are.
Bvh4 collapseToBvh4(const std::vector<gpu::GpuBvhNode>& binary);

// The same nodes with 8-bit planes (GpuBvh4QuantizedNode): each decoded box
// contains the child's box, links unchanged.
std::vector<gpu::GpuBvh4QuantizedNode> quantizeBvh4(const std::vector<gpu::GpuBvh4Node>& nodes);

}  // namespace rt
