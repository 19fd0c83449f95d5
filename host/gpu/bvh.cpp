#include "bvh.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <exception>
#include <mutex>
#include <thread>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include "error.h"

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
Aabb padded(const Aabb& box, float relative) {
    vec3 margin = (glm::abs(box.lo) + glm::abs(box.hi)) * relative;
    return {roundDown(box.lo - margin), roundUp(box.hi + margin)};
}

// 40 SAH levels plus at most 22 median levels (4M primitives) stay below
// RT_BVH_STACK_SIZE.
constexpr uint32_t kSahDepthLimit = 40;

struct BuildPrim {
    Aabb box;
    vec3 centroid;
    uint32_t ref;
};

// Part of the flattened tree: nodes and primitives whose indices start at 0.
struct Fragment {
    std::vector<gpu::GpuBvhNode> nodes;
    std::vector<uint32_t> primitives;
    uint32_t depth = 0;
};

constexpr uint32_t kMaxBins = 64;

// The split decision at one node and the partition it makes; a pure function
// of prims[first, first + count) and the depth, so the tree is the same
// whichever thread builds which subtree.
struct Splitter {
    const BvhOptions& options;
    std::vector<BuildPrim>& prims;

    struct Node {
        Aabb box;
        uint32_t split;  // size of the left part; 0 = leaf
    };

    Node split(uint32_t first, uint32_t count, uint32_t depth) {
        Aabb box, centroids;
        for (uint32_t i = first; i < first + count; ++i) {
            box.grow(prims[i].box);
            centroids.grow(prims[i].centroid);
        }
        uint32_t split = count <= options.maxLeafSize ? 0
                         : depth >= kSahDepthLimit ? medianSplit(first, count, centroids)
                                                   : findSplit(first, count, box, centroids);
        return {box, split};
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
        std::array<Aabb, kMaxBins> binBox;
        std::array<uint32_t, kMaxBins> binCount;
        std::array<float, kMaxBins> rightArea;
        for (int axis = 0; axis < 3; ++axis) {
            float lo = centroids.lo[axis], extent = centroids.hi[axis] - lo;
            if (!(extent > 0.0f)) continue;
            std::fill_n(binBox.begin(), bins, Aabb{});
            std::fill_n(binCount.begin(), bins, 0u);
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

void setBounds(gpu::GpuBvhNode& node, const Aabb& box) {
    node.boundsMin = {box.lo.x, box.lo.y, box.lo.z, 0.0f};
    node.boundsMax = {box.hi.x, box.hi.y, box.hi.z, 0.0f};
}

// Builds the subtree over prims[first, first + count) at node index `node`
// (already allocated); children are appended depth-first, the first child
// directly after its parent, which stores the index of the second.
void buildSubtree(Splitter& splitter, Fragment& out, uint32_t node, uint32_t first, uint32_t count, uint32_t depth) {
    out.depth = std::max(out.depth, depth);
    const Splitter::Node decided = splitter.split(first, count, depth);
    setBounds(out.nodes[node], decided.box);
    if (decided.split == 0) {
        out.nodes[node].childOrFirst = uint32_t(out.primitives.size());
        out.nodes[node].count = count;
        for (uint32_t i = first; i < first + count; ++i) out.primitives.push_back(splitter.prims[i].ref);
        return;
    }
    uint32_t left = uint32_t(out.nodes.size());
    out.nodes.emplace_back();
    buildSubtree(splitter, out, left, first, decided.split, depth + 1);
    uint32_t right = uint32_t(out.nodes.size());
    out.nodes.emplace_back();
    buildSubtree(splitter, out, right, first + decided.split, count - decided.split, depth + 1);
    out.nodes[node].childOrFirst = right;
    out.nodes[node].count = 0;
}

// The top of the tree, split on one thread down to kParallelLevels; its
// leaves are the subtrees the threads build, each into its own Fragment.
struct TopNode {
    Aabb box;
    int left = -1, right = -1;  // indices into the top nodes; -1 for a subtree
    int subtree = -1;           // index into the subtrees
};
struct Subtree {
    uint32_t first, count, depth;
    Fragment fragment;
};

// Enough subtrees that two threads (or more) finish close together.
constexpr uint32_t kParallelLevels = 5;
// Below this many primitives a subtree is not worth a task of its own.
constexpr uint32_t kMinParallelPrims = 4096;

int splitTop(Splitter& splitter, std::vector<TopNode>& top, std::vector<Subtree>& subtrees, uint32_t first,
             uint32_t count, uint32_t depth) {
    const int index = int(top.size());
    top.emplace_back();
    if (depth > kParallelLevels || count < kMinParallelPrims) {
        top[index].subtree = int(subtrees.size());
        subtrees.push_back({first, count, depth, {}});
        return index;
    }
    const Splitter::Node decided = splitter.split(first, count, depth);
    top[index].box = decided.box;
    if (decided.split == 0) {
        top[index].subtree = int(subtrees.size());
        subtrees.push_back({first, count, depth, {}});
        return index;
    }
    const int left = splitTop(splitter, top, subtrees, first, decided.split, depth + 1);
    const int right = splitTop(splitter, top, subtrees, first + decided.split, count - decided.split, depth + 1);
    top[index].left = left;
    top[index].right = right;
    return index;
}

// Lays the top nodes and the subtrees' fragments out depth-first, exactly as
// one recursive build would have, shifting each fragment's indices.
void flatten(const std::vector<TopNode>& top, const std::vector<Subtree>& subtrees, int index, Bvh& bvh) {
    const TopNode& node = top[size_t(index)];
    if (node.subtree >= 0) {
        const Fragment& fragment = subtrees[size_t(node.subtree)].fragment;
        const uint32_t nodeBase = uint32_t(bvh.nodes.size());
        const uint32_t primitiveBase = uint32_t(bvh.primitives.size());
        for (gpu::GpuBvhNode n : fragment.nodes) {
            n.childOrFirst += n.count == 0 ? nodeBase : primitiveBase;
            bvh.nodes.push_back(n);
        }
        bvh.primitives.insert(bvh.primitives.end(), fragment.primitives.begin(), fragment.primitives.end());
        bvh.depth = std::max(bvh.depth, fragment.depth);
        return;
    }
    const uint32_t self = uint32_t(bvh.nodes.size());
    bvh.nodes.emplace_back();
    setBounds(bvh.nodes[self], node.box);
    flatten(top, subtrees, node.left, bvh);
    bvh.nodes[self].childOrFirst = uint32_t(bvh.nodes.size());
    bvh.nodes[self].count = 0;
    flatten(top, subtrees, node.right, bvh);
}

}  // namespace

Aabb bounds(const Sphere& s) { return padded(exactBounds(s), 1e-6f); }

Aabb bounds(const Triangle& t) { return exactBounds(t); }  // exact: min/max of the very floats the kernel reads

Aabb bounds(const Cylinder& c) { return padded(exactBounds(c), 1e-6f); }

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
    if (options.bins < 2 || options.bins > kMaxBins) throw BugError("BVH bins must be in [2, 64]");
    Splitter splitter{options, prims};
    std::vector<TopNode> top;
    std::vector<Subtree> subtrees;
    splitTop(splitter, top, subtrees, 0, uint32_t(prims.size()), 1);

    // Subtrees own disjoint ranges of prims, so threads need no locks; the
    // largest go first so the last to finish is a small one.
    std::vector<size_t> order(subtrees.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(),
                     [&](size_t a, size_t b) { return subtrees[a].count > subtrees[b].count; });
    std::atomic<size_t> next{0};
    std::mutex failureLock;
    std::exception_ptr failure;  // e.g. bad_alloc in a helper thread, rethrown on this one
    auto work = [&] {
        try {
            Splitter local{options, prims};
            for (size_t k; (k = next.fetch_add(1)) < order.size();) {
                Subtree& subtree = subtrees[order[k]];
                subtree.fragment.nodes.reserve(2 * subtree.count / options.maxLeafSize + 1);
                subtree.fragment.nodes.emplace_back();
                buildSubtree(local, subtree.fragment, 0, subtree.first, subtree.count, subtree.depth);
            }
        } catch (...) {
            next = order.size();
            const std::lock_guard<std::mutex> hold(failureLock);
            if (!failure) failure = std::current_exception();
        }
    };
    const unsigned threads = options.threads != 0 ? options.threads : std::max(1u, std::thread::hardware_concurrency());
    std::vector<std::thread> helpers;
    for (unsigned t = 1; t < std::min<size_t>(threads, subtrees.size()); ++t) helpers.emplace_back(work);
    work();
    for (std::thread& helper : helpers) helper.join();
    if (failure) std::rethrow_exception(failure);

    bvh.nodes.reserve(2 * prims.size() / options.maxLeafSize + 1);
    bvh.primitives.reserve(prims.size());
    flatten(top, subtrees, 0, bvh);
    return bvh;
}

}  // namespace rt
