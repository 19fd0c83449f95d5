// The BVH: its structure on the host, and on the device that BVH renders
// equal flat-loop renders pixel for pixel (the same nearest hit, ties resolved
// the same way), including hand-built trees.
#include <cstring>
#include <bit>
#include <cfloat>
#include <functional>
#include <random>
#include <set>

#include <gtest/gtest.h>

#include "bvh.h"
#include "bvh_wide.h"
#include "gpu_scene.h"
#include "gpu_test_env.h"
#include "renderer.h"
#include "scene_loader.h"

namespace rt::test {
namespace {

Scene randomScene(uint32_t seed, int spheres, int triangles, int cylinders) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> pos(-4.0f, 4.0f), size(0.05f, 0.6f), unit(0.0f, 1.0f);
    Scene s;
    s.camera.eye = {0.3f, 0.5f, -7.0f};
    s.camera.lookAt = {0, 0, 0};
    s.render.width = 96;
    s.render.height = 72;
    s.render.maxDepth = 3;
    s.render.background = {0.2f, 0.3f, 0.4f};
    s.materials.push_back({"matte", {0.1f, 0.1f, 0.1f}, {0.7f, 0.4f, 0.2f}, {0.3f, 0.3f, 0.3f}, 20.0f, 0.0f});
    s.materials.push_back({"mirror", {0.0f, 0.0f, 0.0f}, {0.1f, 0.1f, 0.1f}, {0.5f, 0.5f, 0.5f}, 80.0f, 0.7f});
    s.lights.push_back({{3, 6, -5}, {0.8f, 0.8f, 0.8f}});
    s.lights.push_back({{-4, 2, -2}, {0.3f, 0.3f, 0.4f}});
    auto point = [&] { return vec3(pos(rng), pos(rng), pos(rng)); };
    for (int i = 0; i < spheres; ++i) s.spheres.push_back({point(), size(rng), uint32_t(i % 2)});
    for (int i = 0; i < triangles; ++i) {
        vec3 c = point();
        s.triangles.push_back({c, c + vec3(size(rng), 0, size(rng)), c + vec3(0, size(rng), 0), uint32_t(i % 2)});
    }
    for (int i = 0; i < cylinders; ++i) {
        vec3 b = point();
        s.cylinders.push_back({b, b + vec3(size(rng), size(rng), 0), 0.5f * size(rng), unit(rng) < 0.5f, 0});
    }
    return s;
}

Image renderPacked(const GpuScene& g) {
    vk::RenderStats stats;
    return vk::render(gpuContext(), g, {}, stats);
}

Image renderWith(const Scene& s, Accel accel) {
    PackOptions options;
    options.accel = accel;
    return renderPacked(packScene(s, options));
}

void expectIdentical(const Image& a, const Image& b, const std::string& what) {
    ASSERT_EQ(a.rgba.size(), b.rgba.size());
    size_t differing = 0;
    for (size_t i = 0; i < a.rgba.size(); ++i) differing += std::memcmp(&a.rgba[i], &b.rgba[i], sizeof(float)) != 0;
    EXPECT_EQ(differing, 0u) << what;
}

// The box of the primitive a BVH reference (kind << RT_PRIM_KIND_SHIFT | index) names.
Aabb boundsOfRef(const Scene& s, uint32_t ref) {
    const uint32_t kind = ref >> RT_PRIM_KIND_SHIFT, index = ref & RT_PRIM_INDEX_MASK;
    return kind == RT_PRIM_SPHERE     ? bounds(s.spheres[index])
           : kind == RT_PRIM_TRIANGLE ? bounds(s.triangles[index])
                                      : bounds(s.cylinders[index]);
}

// Both leaf sizes the renderer builds with (bvhOptionsFor): the default, and
// the finer leaves of scenes up to kFineLeafPrimitives.
const uint32_t kLeafSizes[] = {BvhOptions{}.maxLeafSize, kFineLeafSize};

BvhOptions withLeafSize(uint32_t leaf) {
    BvhOptions options;
    options.maxLeafSize = leaf;
    return options;
}

TEST(BvhOptionsFor, FineLeavesUpToTheBoundAndTheDefaultAbove) {
    EXPECT_EQ(bvhOptionsFor(1).maxLeafSize, kFineLeafSize);
    EXPECT_EQ(bvhOptionsFor(kFineLeafPrimitives).maxLeafSize, kFineLeafSize);
    EXPECT_EQ(bvhOptionsFor(kFineLeafPrimitives + 1).maxLeafSize, BvhOptions{}.maxLeafSize);
}

// The renderer's own tree (over the primitives packed relative to the eye)
// is built with bvhOptionsFor its primitive count, and not with the default.
TEST(BvhOptionsFor, PackedSceneHoldsTheTreeOfItsOptions) {
    Scene s = randomScene(9, 300, 300, 100);
    PackOptions options;
    options.accel = Accel::Bvh;
    const GpuScene g = packScene(s, options);
    const Bvh expected = buildBvh(eyeRelative(s), bvhOptionsFor(700));
    ASSERT_NE(expected.nodes.size(), buildBvh(eyeRelative(s)).nodes.size());
    ASSERT_EQ(g.bvhNodes.size(), expected.nodes.size());
    EXPECT_EQ(std::memcmp(g.bvhNodes.data(), expected.nodes.data(), expected.nodes.size() * sizeof(BvhNode)), 0);
    EXPECT_EQ(g.bvhPrimitives, expected.primitives);
}

TEST(BvhStructure, EveryPrimitiveOnceAndEveryBoxContainsItsContents) {
    for (uint32_t leaf : kLeafSizes) {
        SCOPED_TRACE("leaves of " + std::to_string(leaf));
        Scene s = randomScene(3, 300, 300, 100);
        Bvh bvh = buildBvh(s, withLeafSize(leaf));
        ASSERT_FALSE(bvh.nodes.empty());
        // SAH may keep a leaf of up to four times the size when splitting costs more.
        for (const BvhNode& n : bvh.nodes) EXPECT_LE(n.count, 4 * leaf);
        EXPECT_LT(bvh.depth, uint32_t(RT_BVH_STACK_SIZE));
        std::multiset<uint32_t> seen(bvh.primitives.begin(), bvh.primitives.end());
        EXPECT_EQ(seen.size(), 700u);
        EXPECT_EQ(std::set<uint32_t>(seen.begin(), seen.end()).size(), 700u);

        auto contains = [](const BvhNode& n, const Aabb& b) {
            for (int k = 0; k < 3; ++k)
                if (!(n.boundsMin[k] <= b.lo[k] && b.hi[k] <= n.boundsMax[k])) return false;
            return true;
        };
        auto nodeBox = [](const BvhNode& n) {
            return Aabb{{n.boundsMin.x, n.boundsMin.y, n.boundsMin.z}, {n.boundsMax.x, n.boundsMax.y, n.boundsMax.z}};
        };
        for (size_t i = 0; i < bvh.nodes.size(); ++i) {
            const BvhNode& n = bvh.nodes[i];
            if (n.count == 0) {
                EXPECT_TRUE(contains(n, nodeBox(bvh.nodes[i + 1]))) << "node " << i;
                EXPECT_TRUE(contains(n, nodeBox(bvh.nodes[n.childOrFirst]))) << "node " << i;
                continue;
            }
            for (uint32_t k = n.childOrFirst; k < n.childOrFirst + n.count; ++k) {
                const uint32_t ref = bvh.primitives[k];
                EXPECT_TRUE(contains(n, boundsOfRef(s, ref))) << "leaf " << i << " primitive " << ref;
            }
        }
    }
}

// The wide tree: every primitive entry in exactly one leaf, every child box
// holding what its link leads to, and half the binary depth, so the kernel's
// stack (three entries pushed per wide level at most) cannot overflow.
TEST(BvhStructure, WideTreeKeepsEveryEntryOnceInsideItsBoxes) {
    for (uint32_t leaf : kLeafSizes) {
        SCOPED_TRACE("leaves of " + std::to_string(leaf));
        Scene s = randomScene(5, 300, 300, 100);
        Bvh bvh = buildBvh(s, withLeafSize(leaf));
        Bvh4 wide = collapseToBvh4(bvh.nodes);
        ASSERT_FALSE(wide.nodes.empty());
        EXPECT_LE(wide.depth, (bvh.depth + 1) / 2);
        EXPECT_LT(3 * wide.depth, uint32_t(RT_BVH4_STACK_SIZE));

        std::vector<int> reached(bvh.primitives.size(), 0);
        // Box of everything below a link, from the primitives it reaches.
        std::function<Aabb(uint32_t)> contents = [&](uint32_t link) {
            Aabb box;
            if (link & RT_BVH4_LEAF) {
                uint32_t first = link & RT_BVH4_FIRST_MASK, count = (link >> RT_BVH4_COUNT_SHIFT) & RT_BVH4_COUNT_MASK;
                for (uint32_t k = first; k < first + count; ++k) {
                    ++reached.at(k);
                    box.grow(boundsOfRef(s, bvh.primitives[k]));
                }
                return box;
            }
            const Bvh4Node& n = wide.nodes.at(link);
            for (int c = 0; c < 4; ++c) {
                if (n.child[c] == RT_BVH4_EMPTY) continue;
                Aabb inside = contents(n.child[c]);
                EXPECT_TRUE(n.minX[c] <= inside.lo.x && n.minY[c] <= inside.lo.y && n.minZ[c] <= inside.lo.z &&
                            inside.hi.x <= n.maxX[c] && inside.hi.y <= n.maxY[c] && inside.hi.z <= n.maxZ[c])
                    << "node " << link << " child " << c;
                box.grow(inside);
            }
            return box;
        };
        contents(0);
        for (size_t k = 0; k < reached.size(); ++k) EXPECT_EQ(reached[k], 1) << "entry " << k;
    }
}

// The kernel walks the quantized nodes: every child box they decode to (as the
// kernel decodes it, origin + code * scale) must contain the exact one, and lie
// within one step of the scale of it, or the walk would miss or waste. Checked
// on a random scene, on one far from the origin and on one flat in y.
TEST(BvhStructure, QuantizedNodesHoldEveryChildBoxWithinOneStep) {
    auto check = [](const Scene& s, const char* what) {
        Bvh4 wide = collapseToBvh4(buildBvh(s).nodes);
        std::vector<gpu::GpuBvh4QuantizedNode> quantized = quantizeBvh4(wide.nodes);
        ASSERT_EQ(quantized.size(), wide.nodes.size());
        for (size_t i = 0; i < wide.nodes.size(); ++i) {
            const Bvh4Node& n = wide.nodes[i];
            const gpu::GpuBvh4QuantizedNode& q = quantized[i];
            EXPECT_EQ(q.child, n.child);
            const float origin[3] = {q.originScaleX.x, q.originScaleX.y, q.originScaleX.z};
            const float scale[3] = {q.originScaleX.w, std::bit_cast<float>(q.planesMax.z),
                                    std::bit_cast<float>(q.planesMax.w)};
            const uint32_t codesMin[3] = {q.planesMin.x, q.planesMin.y, q.planesMin.z};
            const uint32_t codesMax[3] = {q.planesMin.w, q.planesMax.x, q.planesMax.y};
            const gpu::vec4 mins[3] = {n.minX, n.minY, n.minZ}, maxs[3] = {n.maxX, n.maxY, n.maxZ};
            for (int c = 0; c < 4; ++c) {
                if (n.child[c] == RT_BVH4_EMPTY) continue;
                for (int a = 0; a < 3; ++a) {
                    const float lo = origin[a] + float((codesMin[a] >> (8 * c)) & 0xFF) * scale[a];
                    const float hi = origin[a] + float((codesMax[a] >> (8 * c)) & 0xFF) * scale[a];
                    EXPECT_LE(lo, mins[a][c]) << what << " node " << i << " child " << c << " axis " << a;
                    EXPECT_GE(hi, maxs[a][c]) << what << " node " << i << " child " << c << " axis " << a;
                    // One step, plus the one rounding of the sum.
                    const float slack = scale[a] + 2 * std::abs(origin[a] + 255 * scale[a]) * FLT_EPSILON;
                    EXPECT_LE(mins[a][c] - lo, slack) << what << " node " << i << " child " << c << " axis " << a;
                    EXPECT_LE(hi - maxs[a][c], slack) << what << " node " << i << " child " << c << " axis " << a;
                }
            }
        }
    };
    Scene random = randomScene(11, 200, 200, 50);
    check(random, "random scene");
    Scene far = random;
    for (Sphere& sp : far.spheres) sp.center += vec3(1e5f, -3e4f, 7e5f);
    for (Triangle& t : far.triangles) {
        t.v0 += vec3(1e5f, -3e4f, 7e5f);
        t.v1 += vec3(1e5f, -3e4f, 7e5f);
        t.v2 += vec3(1e5f, -3e4f, 7e5f);
    }
    for (Cylinder& c : far.cylinders) {
        c.base += vec3(1e5f, -3e4f, 7e5f);
        c.top += vec3(1e5f, -3e4f, 7e5f);
    }
    check(far, "far from the origin");
    Scene flat = randomScene(12, 0, 300, 0);
    for (Triangle& t : flat.triangles) t.v0.y = t.v1.y = t.v2.y = 0.5f;
    check(flat, "flat in y");
}

// The build splits its top levels on one thread and hands the subtrees below
// to as many threads as asked for: the flattened tree must not depend on how
// many there are or which finished first.
TEST(BvhStructure, ParallelBuildIsTheSameTreeForAnyThreadCount) {
    Scene s = randomScene(11, 40000, 40000, 2000);
    BvhOptions serial;
    serial.threads = 1;
    const Bvh expected = buildBvh(s, serial);
    ASSERT_GT(expected.nodes.size(), 1000u);
    for (unsigned threads : {2u, 3u, 8u}) {
        BvhOptions parallel;
        parallel.threads = threads;
        for (int run = 0; run < 3; ++run) {
            const Bvh bvh = buildBvh(s, parallel);
            ASSERT_EQ(bvh.nodes.size(), expected.nodes.size()) << threads << " threads";
            EXPECT_EQ(std::memcmp(bvh.nodes.data(), expected.nodes.data(), bvh.nodes.size() * sizeof(bvh.nodes[0])), 0)
                << threads << " threads";
            EXPECT_EQ(bvh.primitives, expected.primitives) << threads << " threads";
            EXPECT_EQ(bvh.depth, expected.depth) << threads << " threads";
        }
    }
}

TEST(BvhStructure, IdenticalPrimitivesStillGiveSmallLeavesAndBoundedDepth) {
    Scene s;
    for (int i = 0; i < 5000; ++i) s.spheres.push_back({{1, 2, 3}, 0.5f, 0});
    for (uint32_t leaf : kLeafSizes) {
        Bvh bvh = buildBvh(s, withLeafSize(leaf));
        EXPECT_LT(bvh.depth, uint32_t(RT_BVH_STACK_SIZE)) << "leaves of " << leaf;
        for (const BvhNode& n : bvh.nodes) EXPECT_LE(n.count, leaf) << "leaves of " << leaf;
    }
}

TEST(BvhStructure, CylinderBoundsHoldItsRimPoints) {
    Cylinder c{{0.3f, -1.0f, 2.0f}, {1.7f, 0.4f, 2.9f}, 0.45f, true, 0};
    Aabb box = bounds(c);
    vec3 axis = glm::normalize(c.top - c.base);
    vec3 u = glm::normalize(glm::cross(axis, vec3(0, 0, 1))), v = glm::cross(axis, u);
    for (int i = 0; i < 360; ++i) {
        float a = float(i) * 0.0174533f;
        for (vec3 end : {c.base, c.top}) {
            vec3 p = end + c.radius * (std::cos(a) * u + std::sin(a) * v);
            for (int k = 0; k < 3; ++k) {
                EXPECT_LE(box.lo[k], p[k] + 1e-6f);
                EXPECT_GE(box.hi[k], p[k] - 1e-6f);
            }
        }
    }
}

TEST(BvhRender, RandomScenesMatchTheFlatLoopExactly) {
    for (uint32_t seed : {1u, 2u, 3u}) {
        Scene s = randomScene(seed, 60, 60, 20);
        expectIdentical(renderWith(s, Accel::Bvh), renderWith(s, Accel::None), "seed " + std::to_string(seed));
    }
}

TEST(BvhRender, EyeInsideTheTreeMatchesTheFlatLoop) {
    Scene s = randomScene(9, 80, 80, 10);
    s.camera.eye = {0, 0, 0};  // inside the root box and likely inside inner boxes
    s.camera.lookAt = {1, 0.2f, 0.5f};
    expectIdentical(renderWith(s, Accel::Bvh), renderWith(s, Accel::None), "eye inside");
}

// Coplanar duplicates make every hit a tie: the BVH must resolve each tie
// like the flat loop (the earlier primitive wins).
TEST(BvhRender, TiesResolveLikeTheFlatLoop) {
    Scene s = randomScene(4, 0, 0, 0);
    s.materials[1].kd = {0.1f, 0.9f, 0.1f};
    for (int i = 0; i < 40; ++i) {
        float x = float(i % 8) - 4.0f, y = float(i / 8) - 2.5f;
        s.triangles.push_back({{x, y, 1}, {x + 1.5f, y, 1}, {x, y + 1.5f, 1}, uint32_t(i % 2)});
        s.triangles.push_back({{x, y, 1}, {x + 1.5f, y, 1}, {x, y + 1.5f, 1}, uint32_t((i + 1) % 2)});
    }
    expectIdentical(renderWith(s, Accel::Bvh), renderWith(s, Accel::None), "coplanar duplicates");
}

// An odd image size puts the centre pixel's ray exactly on +z: parallel to
// the x and y slabs; the triangles' boxes have zero thickness in z.
TEST(BvhRender, AxisParallelRaysAndFlatBoxes) {
    Scene s = randomScene(5, 0, 0, 0);
    s.camera.eye = {0, 0, -5};
    s.camera.lookAt = {0, 0, 0};
    s.render.width = 65;
    s.render.height = 49;
    for (int i = 0; i < 50; ++i) {
        float x = float(i % 10) * 0.4f - 2.0f, y = float(i / 10) * 0.4f - 1.0f;
        s.triangles.push_back({{x, y, 0}, {x + 0.4f, y, 0}, {x, y + 0.4f, 0}, uint32_t(i % 2)});
    }
    Image bvh = renderWith(s, Accel::Bvh);
    expectIdentical(bvh, renderWith(s, Accel::None), "axis-parallel");
    EXPECT_NE(bvh.pixel(32, 24)[0], s.render.background.x);  // the centre ray hits a triangle
}

TEST(BvhRender, ShippedScenesMatchTheFlatLoop) {
    for (const char* name : {"showcase.json", "reflections.json", "cylinder.json"}) {
        Scene s = loadSceneFile(std::string(RT_SCENES_DIR) + "/" + name).scene;
        s.render.width = 120;
        s.render.height = 68;
        expectIdentical(renderWith(s, Accel::Bvh), renderWith(s, Accel::None), name);
    }
}

// Hand-built trees through the real kernel: a single leaf; a root box that
// misses every ray (nothing may be drawn even though the sphere is there).
TEST(BvhHandBuilt, SingleLeafAndMissedRoot) {
    Scene s = randomScene(6, 0, 0, 0);
    s.spheres.push_back({{0, 0, 0}, 1.5f, 0});
    GpuScene g = packScene(s, {});
    Image flat = renderPacked(g);

    Aabb box = bounds(s.spheres[0]);
    g.bvhNodes = {{{box.lo.x, box.lo.y, box.lo.z, 0}, {box.hi.x, box.hi.y, box.hi.z, 0}, 0, 1}};
    g.bvhPrimitives = {RT_PRIM_SPHERE << RT_PRIM_KIND_SHIFT};
    g.bvhLeaves = leafEntries(g);
    g.bvh4Nodes = collapseToBvh4(g.bvhNodes).nodes;
    g.bvh4Quantized = quantizeBvh4(g.bvh4Nodes);  // the tree the kernel walks
    g.specialization[RT_SPEC_USE_BVH] = 1;
    expectIdentical(renderPacked(g), flat, "one leaf");

    g.bvhNodes[0].boundsMin = {100, 100, 100, 0};
    g.bvhNodes[0].boundsMax = {101, 101, 101, 0};
    g.bvh4Nodes = collapseToBvh4(g.bvhNodes).nodes;
    g.bvh4Quantized = quantizeBvh4(g.bvh4Nodes);
    Image culled = renderPacked(g);
    for (size_t i = 0; i < culled.rgba.size(); i += 4) ASSERT_EQ(culled.rgba[i], s.render.background.x);
}

TEST(BvhHandBuilt, EmptySceneUsesNoTree) {
    Scene s = randomScene(7, 0, 0, 0);
    PackOptions options;
    options.accel = Accel::Bvh;
    GpuScene g = packScene(s, options);
    EXPECT_EQ(g.specialization[RT_SPEC_USE_BVH], 0u);
    Image image = renderPacked(g);
    for (size_t i = 0; i < image.rgba.size(); i += 4) ASSERT_EQ(image.rgba[i], s.render.background.x);
}

}  // namespace
}  // namespace rt::test
