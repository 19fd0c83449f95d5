#include "bvh.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <limits>
#include <cmath>
#include <exception>
#include <mutex>
#include <optional>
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

// Four floats in one SIMD register (GCC and Clang vector extensions): a
// box's corner in xyz. The build spends its time growing boxes, so a corner
// is grown in one instruction instead of three.
typedef float Float4 __attribute__((vector_size(16)));
typedef int32_t Int4 __attribute__((vector_size(16)));
// Element for element exactly glm::min and glm::max (ties and NaN included),
// so the tree is the one the scalar build made, bit for bit.
inline Float4 minOf(Float4 a, Float4 b) { return b < a ? b : a; }
inline Float4 maxOf(Float4 a, Float4 b) { return a < b ? b : a; }
constexpr float kInf = std::numeric_limits<float>::infinity();

struct Box {
    Float4 lo = {kInf, kInf, kInf, kInf};
    Float4 hi = {-kInf, -kInf, -kInf, -kInf};
};
inline void grow(Box& a, const Box& b) {
    a.lo = minOf(a.lo, b.lo);
    a.hi = maxOf(a.hi, b.hi);
}
inline void grow(Box& a, Float4 p) {
    a.lo = minOf(a.lo, p);
    a.hi = maxOf(a.hi, p);
}
// Aabb::surfaceArea's very arithmetic.
inline float surfaceArea(const Box& b) {
    if (!(b.lo[0] <= b.hi[0])) return 0.0f;
    const Float4 d = b.hi - b.lo;
    return 2.0f * (d[0] * d[1] + d[1] * d[2] + d[2] * d[0]);
}

// A primitive's box; its reference rides in the w lane of `hi` (the lanes
// beyond xyz are never read as coordinates).
struct BuildPrim {
    Box box;
    uint32_t ref() const { return std::bit_cast<uint32_t>(box.hi[3]); }
    Float4 centroid() const { return (box.lo + box.hi) * 0.5f; }
};

// Part of the flattened tree: nodes and primitives whose indices start at 0.
struct Fragment {
    std::vector<BvhNode> nodes;
    std::vector<uint32_t> primitives;
    uint32_t depth = 0;
};

constexpr uint32_t kMaxBins = 64;
// Nodes of at least this many primitives are binned by several threads.
constexpr uint32_t kParallelBinPrims = 1u << 16;

// The box and the centroids' box of a range of primitives.
struct Extent {
    Box box, centroids;
};

Extent extentOf(const std::vector<BuildPrim>& prims, uint32_t first, uint32_t count) {
    Extent e;
    for (uint32_t i = first; i < first + count; ++i) {
        grow(e.box, prims[i].box);
        grow(e.centroids, prims[i].centroid());
    }
    return e;
}

// The split decision at one node and the partition it makes; a pure function
// of prims[first, first + count) and the depth, so the tree is the same
// whichever thread builds which subtree. A node's extent comes from its
// parent's bins (the same unions a loop over its primitives gives), so each
// level reads every primitive once to bin it and once to partition it.
struct Splitter {
    const BvhOptions& options;
    std::vector<BuildPrim>& prims;
    unsigned binThreads = 1;  // threads that bin a large node's primitives (the top levels)

    struct Node {
        uint32_t split;  // size of the left part; 0 = leaf
        Extent left, right;
    };

    Node split(uint32_t first, uint32_t count, uint32_t depth, const Extent& extent) {
        if (count <= options.maxLeafSize) return {0, {}, {}};
        uint32_t left;
        if (depth >= kSahDepthLimit)
            left = medianSplit(first, count, extent.centroids);
        else if (std::optional<Node> sah = findSplit(first, count, extent))
            return *sah;
        else
            left = count / 2;  // all centroids coincide: split by order so leaves stay small
        return {left, extentOf(prims, first, left), extentOf(prims, first + left, count - left)};
    }

    // Past kSahDepthLimit, object-median splits bound the remaining depth by
    // log2(count), so the kernel's fixed traversal stack always suffices.
    uint32_t medianSplit(uint32_t first, uint32_t count, const Box& centroids) {
        const Float4 extent = centroids.hi - centroids.lo;
        int axis = extent[0] >= extent[1] && extent[0] >= extent[2] ? 0 : extent[1] >= extent[2] ? 1 : 2;
        uint32_t half = count / 2;
        std::nth_element(
            prims.begin() + first, prims.begin() + first + half, prims.begin() + first + count,
            [axis](const BuildPrim& a, const BuildPrim& b) { return a.centroid()[axis] < b.centroid()[axis]; });
        return half;
    }

    struct Bin {
        Box box;
        uint32_t count = 0;
    };
    using Bins = std::array<std::array<Bin, kMaxBins>, 3>;
    Bins binned;  // scratch of findSplit; each thread has its own Splitter
    std::array<uint64_t, 3> occupied{};  // per axis, the bins of `binned` that hold primitives

    // Partitions prims[first, first + count) at the cheapest binned SAH plane
    // (all three axes binned in one pass) and returns the left part's size
    // with both parts' extents, or split 0 where a leaf is cheaper; nothing
    // where no plane separates the centroids (they all coincide).
    std::optional<Node> findSplit(uint32_t first, uint32_t count, const Extent& extent) {
        const uint32_t bins = options.bins;
        const Box& centroids = extent.centroids;
        // Only the bins the last node filled need emptying.
        for (int axis = 0; axis < 3; ++axis)
            for (uint64_t bits = occupied[axis]; bits != 0; bits &= bits - 1) binned[axis][std::countr_zero(bits)] = Bin{};
        float scale[3];
        bool splittable[3];
        for (int axis = 0; axis < 3; ++axis) {
            const float width = centroids.hi[axis] - centroids.lo[axis];
            splittable[axis] = width > 0.0f;
            scale[axis] = splittable[axis] ? float(bins) / width : 0.0f;
        }
        const Float4 lo = centroids.lo, scales = {scale[0], scale[1], scale[2], 0.0f};
        auto binRange = [&](Bins& into, uint32_t from, uint32_t to) {
            for (uint32_t i = from; i < to; ++i) {
                const BuildPrim& p = prims[i];
                const Float4 c = p.centroid();
                // (c - lo) * scale lies in [0, bins] (a hair over at the top), so truncation is uint32_t's.
                const Int4 at = __builtin_convertvector((c - lo) * scales, Int4);
                for (int axis = 0; axis < 3; ++axis) {
                    Bin& bin = into[axis][std::min(bins - 1, uint32_t(at[axis]))];
                    grow(bin.box, p.box);
                    ++bin.count;
                }
            }
        };
        const unsigned parts = count >= kParallelBinPrims ? std::max(1u, binThreads) : 1u;
        if (parts == 1) {
            binRange(binned, first, first + count);
        } else {
            // Each part bins its own slice; unions and sums are the same in any order.
            std::vector<Bins> partial(parts - 1);  // constructed empty, all kMaxBins of them
            std::vector<std::thread> helpers;
            auto slice = [&](unsigned k) { return first + uint32_t(uint64_t(count) * k / parts); };
            for (unsigned k = 1; k < parts; ++k)
                helpers.emplace_back([&, k] { binRange(partial[k - 1], slice(k), slice(k + 1)); });
            binRange(binned, slice(0), slice(1));
            for (std::thread& helper : helpers) helper.join();
            for (const Bins& part : partial)
                for (int axis = 0; axis < 3; ++axis)
                    for (uint32_t b = 0; b < bins; ++b) {
                        grow(binned[axis][b].box, part[axis][b].box);
                        binned[axis][b].count += part[axis][b].count;
                    }
        }
        float bestCost = INFINITY;
        int bestAxis = -1;
        uint32_t bestBin = 0;
        std::array<float, kMaxBins> rightArea;
        for (int axis = 0; axis < 3; ++axis) {
            const std::array<Bin, kMaxBins>& bin = binned[axis];
            occupied[axis] = 0;
            for (uint32_t b = 0; b < bins; ++b) occupied[axis] |= uint64_t(bin[b].count != 0) << b;
            if (!splittable[axis]) continue;
            // Sweep from the right for the areas, then from the left for the
            // cost, over the occupied bins only. That is the full sweep's
            // answer: an empty bin leaves both boxes and counts as they were,
            // so its plane costs exactly what the plane before it did and
            // never wins the strict comparison. rightArea[b] is the area of
            // the bins from b up, at each occupied b.
            Box acc;
            for (uint64_t bits = occupied[axis] & ~uint64_t(1); bits != 0; bits &= ~(uint64_t(1) << (63 - std::countl_zero(bits)))) {
                const uint32_t b = 63u - uint32_t(std::countl_zero(bits));
                grow(acc, bin[b].box);
                rightArea[b] = surfaceArea(acc);
            }
            Box leftBox;
            uint32_t leftCount = 0;
            for (uint64_t bits = occupied[axis]; bits != 0;) {
                const uint32_t b = uint32_t(std::countr_zero(bits));
                bits &= bits - 1;
                if (b + 1 >= bins) break;
                grow(leftBox, bin[b].box);
                leftCount += bin[b].count;
                const uint32_t rightCount = count - leftCount;
                if (rightCount == 0) break;  // (bits is empty then too)
                // The next occupied bin above b; its area is that of every bin from b + 1 up.
                const float right = rightArea[uint32_t(std::countr_zero(bits))];
                float cost = surfaceArea(leftBox) * float(leftCount) + right * float(rightCount);
                if (cost < bestCost) {
                    bestCost = cost;
                    bestAxis = axis;
                    bestBin = b;
                }
            }
        }
        if (bestAxis < 0) return std::nullopt;
        // SAH with traversal cost 1 and intersection cost 1 per primitive,
        // relative to this node's area.
        float leafCost = float(count);
        float splitCost = 1.0f + bestCost / std::max(surfaceArea(extent.box), 1e-30f);
        if (splitCost >= leafCost && count <= 4 * options.maxLeafSize) return Node{0, {}, {}};
        Node node{0, {}, {}};
        const std::array<Bin, kMaxBins>& bin = binned[bestAxis];
        for (uint32_t b = 0; b < bins; ++b) grow(b <= bestBin ? node.left.box : node.right.box, bin[b].box);
        const float axisLo = lo[bestAxis], axisScale = scale[bestAxis];
        auto middle = std::partition(prims.begin() + first, prims.begin() + first + count, [&](const BuildPrim& p) {
            return std::min(bins - 1, uint32_t((p.centroid()[bestAxis] - axisLo) * axisScale)) <= bestBin;
        });
        node.split = uint32_t(middle - (prims.begin() + first));
        // The parts' centroid boxes in one pass over the partitioned range:
        // cheaper than growing them per axis and bin while binning.
        for (uint32_t i = first; i < first + count; ++i)
            grow(i < first + node.split ? node.left.centroids : node.right.centroids, prims[i].centroid());
        return node;
    }
};

void setBounds(BvhNode& node, const Box& box) {
    node.boundsMin = {box.lo[0], box.lo[1], box.lo[2], 0.0f};
    node.boundsMax = {box.hi[0], box.hi[1], box.hi[2], 0.0f};
}

// Builds the subtree over prims[first, first + count) at node index `node`
// (already allocated); children are appended depth-first, the first child
// directly after its parent, which stores the index of the second.
void buildSubtree(Splitter& splitter, Fragment& out, uint32_t node, uint32_t first, uint32_t count, uint32_t depth,
                  const Extent& extent) {
    out.depth = std::max(out.depth, depth);
    const Splitter::Node decided = splitter.split(first, count, depth, extent);
    setBounds(out.nodes[node], extent.box);
    if (decided.split == 0) {
        out.nodes[node].childOrFirst = uint32_t(out.primitives.size());
        out.nodes[node].count = count;
        for (uint32_t i = first; i < first + count; ++i) out.primitives.push_back(splitter.prims[i].ref());
        return;
    }
    uint32_t left = uint32_t(out.nodes.size());
    out.nodes.emplace_back();
    buildSubtree(splitter, out, left, first, decided.split, depth + 1, decided.left);
    uint32_t right = uint32_t(out.nodes.size());
    out.nodes.emplace_back();
    buildSubtree(splitter, out, right, first + decided.split, count - decided.split, depth + 1, decided.right);
    out.nodes[node].childOrFirst = right;
    out.nodes[node].count = 0;
}

// The top of the tree, split on one thread down to kParallelLevels; its
// leaves are the subtrees the threads build, each into its own Fragment.
struct TopNode {
    Box box;
    int left = -1, right = -1;  // indices into the top nodes; -1 for a subtree
    int subtree = -1;           // index into the subtrees
};
struct Subtree {
    uint32_t first, count, depth;
    Extent extent;
    Fragment fragment;
};

// Enough subtrees that two threads (or more) finish close together.
constexpr uint32_t kParallelLevels = 5;
// Below this many primitives a subtree is not worth a task of its own.
constexpr uint32_t kMinParallelPrims = 4096;

int splitTop(Splitter& splitter, std::vector<TopNode>& top, std::vector<Subtree>& subtrees, uint32_t first,
             uint32_t count, uint32_t depth, const Extent& extent) {
    const int index = int(top.size());
    top.emplace_back();
    auto asSubtree = [&] {
        top[index].subtree = int(subtrees.size());
        subtrees.push_back({first, count, depth, extent, {}});
        return index;
    };
    if (depth > kParallelLevels || count < kMinParallelPrims) return asSubtree();
    const Splitter::Node decided = splitter.split(first, count, depth, extent);
    top[index].box = extent.box;
    if (decided.split == 0) return asSubtree();
    const int left = splitTop(splitter, top, subtrees, first, decided.split, depth + 1, decided.left);
    const int right =
        splitTop(splitter, top, subtrees, first + decided.split, count - decided.split, depth + 1, decided.right);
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
        for (BvhNode n : fragment.nodes) {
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

namespace {

BuildPrim buildPrim(const Aabb& box, uint32_t kind, size_t index) {
    const uint32_t ref = (kind << RT_PRIM_KIND_SHIFT) | uint32_t(index);
    BuildPrim p;
    p.box.lo = Float4{box.lo.x, box.lo.y, box.lo.z, 0.0f};
    p.box.hi = Float4{box.hi.x, box.hi.y, box.hi.z, std::bit_cast<float>(ref)};
    return p;
}

vec3 xyz(const gpu::vec4& v) { return {v.x, v.y, v.z}; }

Bvh buildOver(std::vector<BuildPrim>& prims, const BvhOptions& options);

}  // namespace

BvhOptions bvhOptionsFor(size_t primitives) {
    BvhOptions options;
    if (primitives <= kFineLeafPrimitives) options.maxLeafSize = kFineLeafSize;
    return options;
}

Bvh buildBvh(const Scene& scene, const BvhOptions& options) {
    std::vector<BuildPrim> prims;
    prims.reserve(scene.spheres.size() + scene.triangles.size() + scene.cylinders.size());
    for (size_t i = 0; i < scene.spheres.size(); ++i) prims.push_back(buildPrim(bounds(scene.spheres[i]), RT_PRIM_SPHERE, i));
    for (size_t i = 0; i < scene.triangles.size(); ++i)
        prims.push_back(buildPrim(bounds(scene.triangles[i]), RT_PRIM_TRIANGLE, i));
    for (size_t i = 0; i < scene.cylinders.size(); ++i)
        prims.push_back(buildPrim(bounds(scene.cylinders[i]), RT_PRIM_CYLINDER, i));
    return buildOver(prims, options);
}

Bvh buildBvh(std::span<const gpu::GpuSphere> spheres, std::span<const gpu::GpuTriangle> triangles,
             std::span<const gpu::GpuCylinder> cylinders, const BvhOptions& options) {
    std::vector<BuildPrim> prims;
    prims.reserve(spheres.size() + triangles.size() + cylinders.size());
    for (size_t i = 0; i < spheres.size(); ++i) {
        const gpu::vec4& c = spheres[i].centerRadius;
        prims.push_back(buildPrim(bounds(Sphere{xyz(c), c.w, 0}), RT_PRIM_SPHERE, i));
    }
    for (size_t i = 0; i < triangles.size(); ++i) {
        const gpu::GpuTriangle& t = triangles[i];
        prims.push_back(buildPrim(bounds(Triangle{xyz(t.v0), xyz(t.v1), xyz(t.v2), 0}), RT_PRIM_TRIANGLE, i));
    }
    for (size_t i = 0; i < cylinders.size(); ++i) {
        const gpu::GpuCylinder& c = cylinders[i];
        prims.push_back(buildPrim(bounds(Cylinder{xyz(c.baseRadius), xyz(c.topCaps), c.baseRadius.w, false, 0}),
                                  RT_PRIM_CYLINDER, i));
    }
    return buildOver(prims, options);
}

namespace {

Bvh buildOver(std::vector<BuildPrim>& prims, const BvhOptions& options) {
    Bvh bvh;
    if (prims.empty()) return bvh;
    if (options.bins < 2 || options.bins > kMaxBins) throw BugError("BVH bins must be in [2, 64]");
    const unsigned threads = options.threads != 0 ? options.threads : std::max(1u, std::thread::hardware_concurrency());
    Splitter splitter{options, prims, threads};
    std::vector<TopNode> top;
    std::vector<Subtree> subtrees;
    splitTop(splitter, top, subtrees, 0, uint32_t(prims.size()), 1, extentOf(prims, 0, uint32_t(prims.size())));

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
                buildSubtree(local, subtree.fragment, 0, subtree.first, subtree.count, subtree.depth, subtree.extent);
            }
        } catch (...) {
            next = order.size();
            const std::lock_guard<std::mutex> hold(failureLock);
            if (!failure) failure = std::current_exception();
        }
    };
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

}  // namespace

}  // namespace rt
