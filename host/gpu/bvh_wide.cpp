#include "bvh_wide.h"

#include <algorithm>
#include <limits>
#include <string>

#include "error.h"

namespace rt {
namespace {

// No child in any slot: empty boxes and RT_BVH4_EMPTY links.
gpu::GpuBvh4Node emptyNode() {
    gpu::GpuBvh4Node node;
    const float inf = std::numeric_limits<float>::infinity();
    node.minX = node.minY = node.minZ = gpu::vec4(inf);
    node.maxX = node.maxY = node.maxZ = gpu::vec4(-inf);
    node.child = gpu::uvec4(RT_BVH4_EMPTY);
    return node;
}

void setChild(gpu::GpuBvh4Node& node, int slot, const gpu::GpuBvhNode& box, uint32_t link) {
    node.minX[slot] = box.boundsMin.x;
    node.minY[slot] = box.boundsMin.y;
    node.minZ[slot] = box.boundsMin.z;
    node.maxX[slot] = box.boundsMax.x;
    node.maxY[slot] = box.boundsMax.y;
    node.maxZ[slot] = box.boundsMax.z;
    node.child[slot] = link;
}

struct Collapser {
    const std::vector<gpu::GpuBvhNode>& binary;
    Bvh4& wide;

    // The wide link of binary node `node`, whose parent wide node is at `depth`.
    uint32_t link(uint32_t node, uint32_t depth) {
        const gpu::GpuBvhNode& n = binary[node];
        if (n.count == 0) return collapse(node, depth + 1);
        if (n.count > RT_BVH4_COUNT_MASK)  // the builder's leaves are smaller
            throw BugError("BVH leaf of " + std::to_string(n.count) + " primitives does not fit a wide-BVH link");
        if (n.childOrFirst > RT_BVH4_FIRST_MASK)
            throw InputError("the scene's BVH lists more than " + std::to_string(RT_BVH4_FIRST_MASK) +
                             " primitives, more than a wide-BVH link can address; render a smaller scene");
        return RT_BVH4_LEAF | (n.count << RT_BVH4_COUNT_SHIFT) | n.childOrFirst;
    }

    // Makes the wide node of binary interior node `node` from its grandchildren
    // (or a child itself where it is a leaf); returns the wide node's index.
    uint32_t collapse(uint32_t node, uint32_t depth) {
        wide.depth = std::max(wide.depth, depth);
        uint32_t children[4];
        int count = 0;
        for (uint32_t child : {node + 1, binary[node].childOrFirst}) {
            if (binary[child].count == 0) {
                children[count++] = child + 1;
                children[count++] = binary[child].childOrFirst;
            } else {
                children[count++] = child;
            }
        }
        uint32_t index = uint32_t(wide.nodes.size());
        wide.nodes.push_back(emptyNode());
        gpu::GpuBvh4Node out = emptyNode();
        for (int c = 0; c < count; ++c) setChild(out, c, binary[children[c]], link(children[c], depth));
        wide.nodes[index] = out;
        return index;
    }
};

}  // namespace

Bvh4 collapseToBvh4(const std::vector<gpu::GpuBvhNode>& binary) {
    Bvh4 wide;
    if (binary.empty()) return wide;
    Collapser collapser{binary, wide};
    if (binary[0].count == 0) {
        collapser.collapse(0, 1);
    } else {
        // A tree that is one leaf: a root whose only child is that leaf.
        wide.nodes.push_back(emptyNode());
        setChild(wide.nodes[0], 0, binary[0], collapser.link(0, 1));
        wide.depth = 1;
    }
    return wide;
}

}  // namespace rt
