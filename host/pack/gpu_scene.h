// rt::Scene -> the std430 arrays, frame parameters and specialization
// constants the render kernel consumes. Pure: no Vulkan calls here.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "bvh_wide.h"
#include "host_device.h"
#include "scene.h"

namespace rt {

using Specialization = std::array<uint32_t, RT_SPEC_COUNT>;

enum class Accel { Auto, None, Bvh };

// `auto` switches from the flat loop to the BVH at this many primitives,
// where tools/bench/scaling.py (docs/bench/scaling.md, which states the
// measured crossover, and docs/cli.md) puts the crossover for spheres and
// meshes on lavapipe of Mesa 25.0.
constexpr size_t kBvhCrossoverPrimitives = 16;

struct GpuScene {
    gpu::FrameParams frame{};
    std::vector<gpu::GpuSphere> spheres;
    std::vector<gpu::GpuTriangle> triangles;
    std::vector<gpu::GpuVertexNormals> normals;
    std::vector<gpu::GpuCylinder> cylinders;
    std::vector<BvhNode> bvhNodes;    // the binary tree; empty without a BVH
    std::vector<Bvh4Node> bvh4Nodes;  // the 4-wide tree, collapsed from it
    std::vector<gpu::GpuBvh4QuantizedNode> bvh4Quantized;  // what the kernel walks: bvh4Nodes quantized
    std::vector<uint32_t> bvhPrimitives;             // RT_PRIM_* << RT_PRIM_KIND_SHIFT | index, leaf order
    std::vector<gpu::GpuBvhLeafEntry> bvhLeaves;     // those primitives themselves (leafEntries), what the kernel reads
    uint32_t bvhDepth = 0;
    double bvhBuildSeconds = 0.0;
    std::vector<gpu::GpuMaterial> materials;
    std::vector<gpu::GpuLight> lights;
    Specialization specialization{};  // the scene's constants; a pass sets its own (samples, listed, progress)
    Precision precision = Precision::Float32;
    uint32_t width = 0;
    uint32_t height = 0;
};

struct PackOptions {
    bool countRays = false;
    Accel accel = Accel::Auto;
    bool specialize = true;  // false: the general kernel (for measuring what specialization gains)
    bool writeAovs = false;  // depth, normal and albedo of the primary hit
};

Accel chooseAccel(const Scene& scene, Accel requested);

// The kernel's arrays, frame and specialization for a scene. Everything is
// packed relative to the eye (eyeRelative), so the kernel's float32 error
// grows with the distance from the eye, not from the world's origin.
GpuScene packScene(const Scene& scene, const PackOptions& options);

// The scene moved so that the eye sits at the origin, each point's
// difference taken in double and rounded once; directions, materials and
// settings as they were, vertex normals left out (they do not move). A scene
// whose coordinates are exact after the move packs to the same arrays
// wherever it sits.
Scene eyeRelative(const Scene& scene);

// One primitive as its kernel array holds it (a triangle with the host's
// zero-area verdict in v0.w); the test kernels' queries are built with these.
gpu::GpuSphere packSphere(const Sphere& s);
gpu::GpuTriangle packTriangle(const Triangle& t);
gpu::GpuCylinder packCylinder(const Cylinder& c);

// The geometry of each primitive bvhPrimitives refers to, copied from the
// packed arrays in the same order.
std::vector<gpu::GpuBvhLeafEntry> leafEntries(const GpuScene& scene);

// Camera basis as the scene format defines it (forward, right, up'), scaled
// by the field of view; exposed for tests and tools.
struct CameraBasis {
    vec3 forward, rightScaled, upScaled;
};
CameraBasis cameraBasis(const Camera& camera, int width, int height);

// One line naming what the kernel was specialized to, e.g.
// "spheres=3 triangles=2 cylinders=0 lights=1 depth=5 accel=none triangle=watertight ...".
std::string describeSpecialization(const GpuScene& gpuScene);

}  // namespace rt
