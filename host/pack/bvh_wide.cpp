#include "bvh_wide.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <string>

#include "error.h"

namespace rt {
namespace {

// No child in any slot: empty boxes and RT_BVH4_EMPTY links.
Bvh4Node emptyNode() {
    Bvh4Node node;
    const float inf = std::numeric_limits<float>::infinity();
    node.minX = node.minY = node.minZ = gpu::vec4(inf);
    node.maxX = node.maxY = node.maxZ = gpu::vec4(-inf);
    node.child = gpu::uvec4(RT_BVH4_EMPTY);
    return node;
}

void setChild(Bvh4Node& node, int slot, const BvhNode& box, uint32_t link) {
    node.minX[slot] = box.boundsMin.x;
    node.minY[slot] = box.boundsMin.y;
    node.minZ[slot] = box.boundsMin.z;
    node.maxX[slot] = box.boundsMax.x;
    node.maxY[slot] = box.boundsMax.y;
    node.maxZ[slot] = box.boundsMax.z;
    node.child[slot] = link;
}

struct Collapser {
    const std::vector<BvhNode>& binary;
    Bvh4& wide;

    // The wide link of binary node `node`, whose parent wide node is at `depth`.
    uint32_t link(uint32_t node, uint32_t depth) {
        const BvhNode& n = binary[node];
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
        Bvh4Node out = emptyNode();
        for (int c = 0; c < count; ++c) setChild(out, c, binary[children[c]], link(children[c], depth));
        wide.nodes[index] = out;
        return index;
    }
};

// Decoding as the kernel does: one rounding of an exact product's sum.
float decode(float origin, uint32_t code, float scale) { return origin + float(code) * scale; }

// The power-of-two scale at which code 255 reaches `hi` from `lo`.
float planeScale(float lo, float hi) {
    float scale = 0x1p-100f;
    if (hi > lo) scale = std::max(scale, std::exp2(std::ceil(std::log2((hi - lo) / 255.0f))));
    while (decode(lo, 255, scale) < hi) scale *= 2.0f;
    if (!std::isfinite(decode(lo, 255, scale)))
        throw InputError("the scene spans more than a float can hold for its BVH; render a smaller scene");
    return scale;
}

// The largest code whose plane lies at or below v, or the smallest at or above.
uint32_t codeBelow(float lo, float scale, float v) {
    auto q = uint32_t(std::clamp(std::floor((v - lo) / scale), 0.0f, 255.0f));
    while (q > 0 && decode(lo, q, scale) > v) --q;
    return q;
}
uint32_t codeAbove(float lo, float scale, float v) {
    auto q = uint32_t(std::clamp(std::ceil((v - lo) / scale), 0.0f, 255.0f));
    while (q < 255 && decode(lo, q, scale) < v) ++q;
    return q;
}

gpu::GpuBvh4QuantizedNode quantize(const Bvh4Node& n) {
    const gpu::vec4* mins[3] = {&n.minX, &n.minY, &n.minZ};
    const gpu::vec4* maxs[3] = {&n.maxX, &n.maxY, &n.maxZ};
    gpu::GpuBvh4QuantizedNode q{};
    q.child = n.child;
    float origin[3] = {0, 0, 0}, scale[3] = {1, 1, 1};
    uint32_t codesMin[3] = {0, 0, 0}, codesMax[3] = {0, 0, 0};
    for (int axis = 0; axis < 3; ++axis) {
        float lo = std::numeric_limits<float>::infinity(), hi = -lo;
        for (int c = 0; c < 4; ++c) {
            if (n.child[c] == RT_BVH4_EMPTY) continue;
            lo = std::min(lo, (*mins[axis])[c]);
            hi = std::max(hi, (*maxs[axis])[c]);
        }
        if (lo > hi) lo = hi = 0.0f;  // no child at all
        origin[axis] = lo;
        scale[axis] = planeScale(lo, hi);
        for (int c = 0; c < 4; ++c) {
            // An empty slot decodes to an inverted box; the kernel skips it by its link.
            uint32_t qMin = 255, qMax = 0;
            if (n.child[c] != RT_BVH4_EMPTY) {
                qMin = codeBelow(lo, scale[axis], (*mins[axis])[c]);
                qMax = codeAbove(lo, scale[axis], (*maxs[axis])[c]);
            }
            codesMin[axis] |= qMin << (8 * c);
            codesMax[axis] |= qMax << (8 * c);
        }
    }
    q.originScaleX = {origin[0], origin[1], origin[2], scale[0]};
    q.planesMin = {codesMin[0], codesMin[1], codesMin[2], codesMax[0]};
    q.planesMax = {codesMax[1], codesMax[2], std::bit_cast<uint32_t>(scale[1]), std::bit_cast<uint32_t>(scale[2])};
    return q;
}

}  // namespace

std::vector<gpu::GpuBvh4QuantizedNode> quantizeBvh4(const std::vector<Bvh4Node>& nodes) {
    std::vector<gpu::GpuBvh4QuantizedNode> out;
    out.reserve(nodes.size());
    for (const Bvh4Node& n : nodes) out.push_back(quantize(n));
    return out;
}

Bvh4 collapseToBvh4(const std::vector<BvhNode>& binary) {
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
