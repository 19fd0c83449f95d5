#include "bvh.h"

#include <algorithm>
#include <cmath>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

namespace rt {
namespace {

// One float ulp outwards per bound, plus a relative margin for the rounding
// of centre ± radius and of the cylinder's extent.
vec3 roundDown(vec3 v) {
    return {std::nextafter(v.x, -INFINITY), std::nextafter(v.y, -INFINITY), std::nextafter(v.z, -INFINITY)};
}
vec3 roundUp(vec3 v) {
    return {std::nextafter(v.x, INFINITY), std::nextafter(v.y, INFINITY), std::nextafter(v.z, INFINITY)};
}
Aabb padded(vec3 lo, vec3 hi, float relative) {
    vec3 margin = (glm::abs(lo) + glm::abs(hi)) * relative;
    return {roundDown(lo - margin), roundUp(hi + margin)};
}

// 40 SAH levels plus at most 22 median levels (4M primitives) stay below
// RT_BVH_STACK_SIZE.
constexpr uint32_t kSahDepthLimit = 40;

struct BuildPrim {
    Aabb box;
    vec3 centroid;
    uint32_t ref;
};

struct Builder {
    const BvhOptions& options;
    std::vector<BuildPrim>& prims;
    Bvh& bvh;

    // Builds the subtree over prims[first, first + count) at node index `node`
    // (already allocated) and returns nothing; children are appended
    // depth-first, the first child directly after its parent.
    void build(uint32_t node, uint32_t first, uint32_t count, uint32_t depth) {
        bvh.depth = std::max(bvh.depth, depth);
        Aabb box, centroids;
        for (uint32_t i = first; i < first + count; ++i) {
            box.grow(prims[i].box);
            centroids.grow(prims[i].centroid);
        }
        setBounds(node, box);

        uint32_t split = count <= options.maxLeafSize ? 0
                         : depth >= kSahDepthLimit ? medianSplit(first, count, centroids)
                                                   : findSplit(first, count, box, centroids);
        if (split == 0) {
            makeLeaf(node, first, count);
            return;
        }
        uint32_t left = uint32_t(bvh.nodes.size());
        bvh.nodes.emplace_back();
        build(left, first, split, depth + 1);
        uint32_t right = uint32_t(bvh.nodes.size());
        bvh.nodes.emplace_back();
        build(right, first + split, count - split, depth + 1);
        bvh.nodes[node].childOrFirst = right;
        bvh.nodes[node].count = 0;
    }

    void setBounds(uint32_t node, const Aabb& box) {
        bvh.nodes[node].boundsMin = {box.lo.x, box.lo.y, box.lo.z, 0.0f};
        bvh.nodes[node].boundsMax = {box.hi.x, box.hi.y, box.hi.z, 0.0f};
    }

    void makeLeaf(uint32_t node, uint32_t first, uint32_t count) {
        bvh.nodes[node].childOrFirst = uint32_t(bvh.primitives.size());
        bvh.nodes[node].count = count;
        for (uint32_t i = first; i < first + count; ++i) bvh.primitives.push_back(prims[i].ref);
    }

    // Past kSahDepthLimit, object-median splits bound the remaining depth by
    // log2(count), so the kernel's fixed traversal stack always suffices.
    uint32_t medianSplit(uint32_t first, uint32_t count, const Aabb& centroids) {
        vec3 extent = centroids.hi - centroids.lo;
        int axis = extent.x >= extent.y && extent.x >= extent.z ? 0 : extent.y >= extent.z ? 1 : 2;
        uint32_t half = count / 2;
        std::nth_element(prims.begin() + first, prims.begin() + first + half, prims.begin() + first + count,
                         [axis](const BuildPrim& a, const BuildPrim& b) { return a.centroid[axis] < b.centroid[axis]; });
        return half;
    }

    // Partitions prims[first, first + count) at the cheapest binned SAH plane
    // and returns the size of the left part; 0 means a leaf is cheaper.
    uint32_t findSplit(uint32_t first, uint32_t count, const Aabb& box, const Aabb& centroids) {
        const uint32_t bins = options.bins;
        float bestCost = INFINITY;
        int bestAxis = -1;
        uint32_t bestBin = 0;
        std::vector<Aabb> binBox(bins);
        std::vector<uint32_t> binCount(bins);
        std::vector<float> rightArea(bins);
        for (int axis = 0; axis < 3; ++axis) {
            float lo = centroids.lo[axis], extent = centroids.hi[axis] - lo;
            if (!(extent > 0.0f)) continue;
            std::fill(binBox.begin(), binBox.end(), Aabb{});
            std::fill(binCount.begin(), binCount.end(), 0u);
            float scale = float(bins) / extent;
            for (uint32_t i = first; i < first + count; ++i) {
                uint32_t b = std::min(bins - 1, uint32_t((prims[i].centroid[axis] - lo) * scale));
                binBox[b].grow(prims[i].box);
                ++binCount[b];
            }
            // Sweep from the right for the areas, then from the left for the cost.
            Aabb acc;
            for (uint32_t b = bins - 1; b > 0; --b) {
                acc.grow(binBox[b]);
                rightArea[b] = acc.surfaceArea();
            }
            Aabb leftBox;
            uint32_t leftCount = 0;
            for (uint32_t b = 0; b + 1 < bins; ++b) {
                leftBox.grow(binBox[b]);
                leftCount += binCount[b];
                uint32_t rightCount = count - leftCount;
                if (leftCount == 0 || rightCount == 0) continue;
                float cost = leftBox.surfaceArea() * float(leftCount) + rightArea[b + 1] * float(rightCount);
                if (cost < bestCost) {
                    bestCost = cost;
                    bestAxis = axis;
                    bestBin = b;
                }
            }
        }
        // SAH with traversal cost 1 and intersection cost 1 per primitive,
        // relative to this node's area.
        float leafCost = float(count);
        float splitCost = 1.0f + bestCost / std::max(box.surfaceArea(), 1e-30f);
        if (bestAxis < 0) {
            // All centroids coincide: no plane separates them; split by order
            // so leaves stay small.
            return count > options.maxLeafSize ? count / 2 : 0;
        }
        if (splitCost >= leafCost && count <= 4 * options.maxLeafSize) return 0;
        float lo = centroids.lo[bestAxis];
        float scale = float(bins) / (centroids.hi[bestAxis] - lo);
        auto middle = std::partition(prims.begin() + first, prims.begin() + first + count, [&](const BuildPrim& p) {
            return std::min(bins - 1, uint32_t((p.centroid[bestAxis] - lo) * scale)) <= bestBin;
        });
        return uint32_t(middle - (prims.begin() + first));
    }
};

}  // namespace

void Aabb::grow(const Aabb& b) {
    lo = glm::min(lo, b.lo);
    hi = glm::max(hi, b.hi);
}
void Aabb::grow(const vec3& p) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
}
float Aabb::surfaceArea() const {
    if (empty()) return 0.0f;
    vec3 d = hi - lo;
    return 2.0f * (d.x * d.y + d.y * d.z + d.z * d.x);
}

Aabb bounds(const Sphere& s) { return padded(s.center - s.radius, s.center + s.radius, 1e-6f); }

Aabb bounds(const Triangle& t) {
    Aabb b;
    b.grow(t.v0);
    b.grow(t.v1);
    b.grow(t.v2);
    return b;  // exact: min/max of the very floats the kernel reads
}

Aabb bounds(const Cylinder& c) {
    // A disk of radius r with unit normal a extends r·sqrt(1 - a_i^2) along axis i.
    vec3 axis = c.top - c.base;
    float len2 = glm::dot(axis, axis);
    vec3 a2 = len2 > 0.0f ? axis * axis / len2 : vec3(0.0f);
    vec3 extent = c.radius * glm::sqrt(glm::max(vec3(0.0f), 1.0f - a2));
    return padded(glm::min(c.base, c.top) - extent, glm::max(c.base, c.top) + extent, 1e-6f);
}

Bvh buildBvh(const Scene& scene, const BvhOptions& options) {
    std::vector<BuildPrim> prims;
    prims.reserve(scene.spheres.size() + scene.triangles.size() + scene.cylinders.size());
    auto add = [&](const Aabb& box, uint32_t kind, size_t index) {
        prims.push_back({box, (box.lo + box.hi) * 0.5f, (kind << RT_PRIM_KIND_SHIFT) | uint32_t(index)});
    };
    for (size_t i = 0; i < scene.spheres.size(); ++i) add(bounds(scene.spheres[i]), RT_PRIM_SPHERE, i);
    for (size_t i = 0; i < scene.triangles.size(); ++i) add(bounds(scene.triangles[i]), RT_PRIM_TRIANGLE, i);
    for (size_t i = 0; i < scene.cylinders.size(); ++i) add(bounds(scene.cylinders[i]), RT_PRIM_CYLINDER, i);

    Bvh bvh;
    if (prims.empty()) return bvh;
    bvh.nodes.reserve(2 * prims.size() / options.maxLeafSize + 1);
    bvh.primitives.reserve(prims.size());
    bvh.nodes.emplace_back();
    Builder builder{options, prims, bvh};
    builder.build(0, 0, uint32_t(prims.size()), 1);
    return bvh;
}

}  // namespace rt
