#include "gpu_scene.h"

#include <bit>
#include <cmath>
#include <cstddef>
#include <future>
#include <sstream>

#include <glm/geometric.hpp>

#include "bvh.h"
#include "bvh_wide.h"
#include "error.h"
#include "methods.h"
#include "stopwatch.h"
#include "zero_area.h"

namespace rt {
namespace {

// The GLSL side reads these as std430 arrays of vec4/uint; any drift in the
// C++ layout must fail to compile.
static_assert(sizeof(gpu::GpuSphere) == 32 && offsetof(gpu::GpuSphere, material) == 16);
static_assert(sizeof(gpu::GpuTriangle) == 64 && offsetof(gpu::GpuTriangle, material) == 48);
static_assert(sizeof(gpu::GpuCylinder) == 48 && offsetof(gpu::GpuCylinder, material) == 32);
static_assert(sizeof(gpu::GpuMaterial) == 64);
static_assert(sizeof(gpu::GpuLight) == 32);
static_assert(sizeof(gpu::FrameParams) == 176 && offsetof(gpu::FrameParams, sceneCounts) == 160);
static_assert(sizeof(gpu::GpuVertexNormals) == 48);
static_assert(sizeof(BvhNode) == 48 && offsetof(BvhNode, childOrFirst) == 32);
static_assert(sizeof(gpu::GpuSphere) == 16 * RT_TEXELS_SPHERE && sizeof(gpu::GpuTriangle) == 16 * RT_TEXELS_TRIANGLE &&
              sizeof(gpu::GpuCylinder) == 16 * RT_TEXELS_CYLINDER && sizeof(gpu::GpuMaterial) == 16 * RT_TEXELS_MATERIAL &&
              sizeof(gpu::GpuLight) == 16 * RT_TEXELS_LIGHT &&
              sizeof(gpu::GpuVertexNormals) == 16 * RT_TEXELS_VERTEX_NORMALS);
static_assert(sizeof(gpu::GpuBvh4QuantizedNode) == 16 * RT_TEXELS_BVH4_QUANTIZED_NODE);
static_assert(sizeof(gpu::GpuBvhLeafEntry) == 16 * RT_TEXELS_BVH_LEAF_ENTRY);
static_assert(sizeof(gpu::TileParams) == 32);
static_assert(sizeof(gpu::RayCounters) == 48);
static_assert(RT_MAX_DEPTH_LIMIT == kMaxReflectionDepth, "the kernel's ray stack holds the deepest tree a scene may ask for");

static_assert(uint32_t(TriangleMethod::Cramer) == RT_TRIANGLE_CRAMER);
static_assert(uint32_t(TriangleMethod::MollerTrumbore) == RT_TRIANGLE_MOLLER_TRUMBORE);
static_assert(uint32_t(TriangleMethod::Watertight) == RT_TRIANGLE_WATERTIGHT);
static_assert(uint32_t(SphereMethod::Naive) == RT_SPHERE_NAIVE);
static_assert(uint32_t(SphereMethod::Stable) == RT_SPHERE_STABLE);
static_assert(uint32_t(CylinderMethod::Basic) == RT_CYLINDER_BASIC);
static_assert(uint32_t(CylinderMethod::Robust) == RT_CYLINDER_ROBUST);
static_assert(uint32_t(OffsetMethod::Fixed) == RT_OFFSET_FIXED);
static_assert(uint32_t(OffsetMethod::Normal) == RT_OFFSET_NORMAL);
static_assert(uint32_t(OffsetMethod::Scaled) == RT_OFFSET_SCALED);
static_assert(uint32_t(OffsetMethod::WachterBinder) == RT_OFFSET_WACHTER_BINDER);
static_assert(uint32_t(OffsetMethod::ErrorBounds) == RT_OFFSET_ERROR_BOUNDS);

gpu::vec4 point4(const vec3& v, float w = 0.0f) { return {v.x, v.y, v.z, w}; }

}  // namespace

CameraBasis cameraBasis(const Camera& camera, int width, int height) {
    vec3 forward = glm::normalize(camera.lookAt - camera.eye);
    vec3 right = glm::normalize(glm::cross(forward, camera.up));
    vec3 up = glm::cross(right, forward);
    float tanHalf = std::tan(camera.fovYDeg * 0.5f * 3.14159265358979f / 180.0f);
    float aspect = float(width) / float(height);
    return {forward, right * (tanHalf * aspect), up * tanHalf};
}

Accel chooseAccel(const Scene& scene, Accel requested) {
    size_t primitives = scene.spheres.size() + scene.triangles.size() + scene.cylinders.size();
    if (primitives == 0) return Accel::None;  // nothing to build a tree over
    if (requested != Accel::Auto) return requested;
    return primitives >= kBvhCrossoverPrimitives ? Accel::Bvh : Accel::None;
}

std::vector<gpu::GpuBvhLeafEntry> leafEntries(const GpuScene& scene) {
    std::vector<gpu::GpuBvhLeafEntry> entries;
    entries.reserve(scene.bvhPrimitives.size());
    for (uint32_t ref : scene.bvhPrimitives) {
        const uint32_t index = ref & RT_PRIM_INDEX_MASK;
        gpu::GpuBvhLeafEntry e{};
        switch (ref >> RT_PRIM_KIND_SHIFT) {
            case RT_PRIM_SPHERE: e.a = scene.spheres.at(index).centerRadius; break;
            case RT_PRIM_TRIANGLE: {
                const gpu::GpuTriangle& t = scene.triangles.at(index);
                e = {t.v0, t.v1, t.v2};
                break;
            }
            case RT_PRIM_CYLINDER: {
                const gpu::GpuCylinder& c = scene.cylinders.at(index);
                e.a = c.baseRadius;
                e.b = c.topCaps;
                break;
            }
            default: throw BugError("BVH primitive reference of no kind");
        }
        e.c.w = std::bit_cast<float>(ref);
        entries.push_back(e);
    }
    return entries;
}

gpu::GpuSphere packSphere(const Sphere& s) { return {point4(s.center, s.radius), s.material, 0, 0, 0}; }

gpu::GpuTriangle packTriangle(const Triangle& t) {
    const uint32_t zeroArea = (zeroAreaInFloat32(t) ? RT_TRIANGLE_ZERO_AREA_F32 : 0u) |
                              (zeroAreaInFloat64(t) ? RT_TRIANGLE_ZERO_AREA_F64 : 0u);
    return {point4(t.v0, float(zeroArea)), point4(t.v1), point4(t.v2), t.material, uint32_t(t.normals + 1), 0, 0};
}

gpu::GpuCylinder packCylinder(const Cylinder& c) {
    return {point4(c.base, c.radius), point4(c.top, c.caps ? 1.0f : 0.0f), c.material, 0, 0, 0};
}

namespace {

// A point moved by -origin: the difference taken in double and rounded once
// to float (exact wherever the two are within a factor of two, by Sterbenz).
point3 relativeTo(const point3& p, const point3& origin) {
    return point3(glm::dvec3(p) - glm::dvec3(origin));
}

}  // namespace

namespace {

// Each primitive moved by -eye, as eyeRelative and packScene move it.
Sphere movedBy(Sphere s, const point3& eye) {
    s.center = relativeTo(s.center, eye);
    return s;
}
Triangle movedBy(Triangle t, const point3& eye) {
    t.v0 = relativeTo(t.v0, eye);
    t.v1 = relativeTo(t.v1, eye);
    t.v2 = relativeTo(t.v2, eye);
    return t;
}
Cylinder movedBy(Cylinder c, const point3& eye) {
    c.base = relativeTo(c.base, eye);
    c.top = relativeTo(c.top, eye);
    return c;
}

// Everything of eyeRelative(scene) but its primitives.
Scene eyeRelativeSettings(const Scene& scene) {
    const point3 eye = scene.camera.eye;
    Scene local;
    local.camera = scene.camera;
    local.camera.eye = point3(0.0f);
    local.camera.lookAt = relativeTo(scene.camera.lookAt, eye);
    local.render = scene.render;
    local.methods = scene.methods;
    local.materials = scene.materials;
    local.lights = scene.lights;
    for (PointLight& l : local.lights) l.position = relativeTo(l.position, eye);
    return local;
}

}  // namespace

Scene eyeRelative(const Scene& scene) {
    const point3 eye = scene.camera.eye;
    Scene local = eyeRelativeSettings(scene);
    local.spheres.reserve(scene.spheres.size());
    for (const Sphere& s : scene.spheres) local.spheres.push_back(movedBy(s, eye));
    local.triangles.reserve(scene.triangles.size());
    for (const Triangle& t : scene.triangles) local.triangles.push_back(movedBy(t, eye));
    local.cylinders.reserve(scene.cylinders.size());
    for (const Cylinder& c : scene.cylinders) local.cylinders.push_back(movedBy(c, eye));
    return local;  // vertex normals are directions: packScene takes them from the scene as given
}

namespace {

// The camera, the colours without a surface, the offset epsilon and the ray
// tree's bounds; the primitive and light counts are filled in by packScene.
gpu::FrameParams frameOf(const Scene& scene, uint32_t treeDepth) {
    const RenderSettings& r = scene.render;
    CameraBasis basis = cameraBasis(scene.camera, r.width, r.height);
    gpu::FrameParams frame{};
    frame.eye = point4(scene.camera.eye);
    frame.forward = point4(basis.forward);
    frame.rightScaled = point4(basis.rightScaled);
    frame.upScaled = point4(basis.upScaled);
    frame.background = point4(r.background, 1.0f);
    frame.ambient = point4(r.ambient);
    frame.offsetParams = {scene.methods.epsilon, 0.0f, 0.0f, 0.0f};
    frame.imageSize = {uint32_t(r.width), uint32_t(r.height), 0u, 0u};
    frame.treeDepth = {treeDepth, 0u, 0u, 0u};
    frame.treeParams = {r.minWeight, 0.0f, 0.0f, 0.0f};
    return frame;
}

// The primitives, moved by -eye (eyeRelative's move, one primitive at a
// time instead of a moved copy of the scene), and the materials and lights
// of the eye-relative settings, as the kernel's arrays, in scene order.
void packArrays(const Scene& given, const Scene& settings, GpuScene& out) {
    const point3 eye = given.camera.eye;
    out.spheres.reserve(given.spheres.size());
    out.triangles.reserve(given.triangles.size());
    out.normals.reserve(given.vertexNormals.size());
    out.cylinders.reserve(given.cylinders.size());
    for (const Sphere& s : given.spheres) out.spheres.push_back(packSphere(movedBy(s, eye)));
    for (const Triangle& t : given.triangles) out.triangles.push_back(packTriangle(movedBy(t, eye)));
    for (const VertexNormals& n : given.vertexNormals)
        out.normals.push_back({point4(n.n0), point4(n.n1), point4(n.n2)});
    for (const Cylinder& c : given.cylinders) out.cylinders.push_back(packCylinder(movedBy(c, eye)));
    for (const Material& m : settings.materials)
        out.materials.push_back({point4(m.ka, m.shininess), point4(m.kd, m.reflectivity), point4(m.ks),
                                 {m.transparency, m.ior, 0.0f, 0.0f}});
    for (const PointLight& l : settings.lights) out.lights.push_back({point4(l.position), point4(l.intensity)});
}

// The binary BVH over the packed primitives (the very floats the kernel
// reads), collapsed to the 4-wide tree the kernel walks, quantized, with its
// leaf entries; all of it timed as the build.
void buildAcceleration(GpuScene& out) {
    const auto start = Clock::now();
    Bvh bvh = buildBvh(out.spheres, out.triangles, out.cylinders,
                       bvhOptionsFor(out.spheres.size() + out.triangles.size() + out.cylinders.size()));
    out.bvhNodes = std::move(bvh.nodes);
    out.bvhPrimitives = std::move(bvh.primitives);
    out.bvhDepth = bvh.depth;
    // The leaf entries need only the primitives' order: copied on a second
    // thread while this one collapses and quantizes the nodes.
    std::future<std::vector<gpu::GpuBvhLeafEntry>> leaves =
        std::async(std::launch::async, [&out] { return leafEntries(out); });
    out.bvh4Nodes = collapseToBvh4(out.bvhNodes).nodes;
    out.bvh4Quantized = quantizeBvh4(out.bvh4Nodes);
    out.bvhLeaves = leaves.get();
    out.bvhBuildSeconds = secondsSince(start);
}

// The scene's specialization constants. Those of a pass (samples, a pixel
// list, progress counting) are the renderer's to set, per pass.
Specialization sceneSpecialization(const Scene& scene, const GpuScene& packed, const PackOptions& options,
                                   bool useBvh, bool anyTransparent) {
    Specialization spec{};
    spec[RT_SPEC_SPHERE_COUNT] = uint32_t(packed.spheres.size());
    spec[RT_SPEC_TRIANGLE_COUNT] = uint32_t(packed.triangles.size());
    spec[RT_SPEC_CYLINDER_COUNT] = uint32_t(packed.cylinders.size());
    spec[RT_SPEC_LIGHT_COUNT] = uint32_t(packed.lights.size());
    // No reflective or transparent material: the bounce loop compiles away entirely.
    spec[RT_SPEC_MAX_DEPTH] = packed.frame.treeDepth.x;
    spec[RT_SPEC_TRIANGLE_METHOD] = uint32_t(scene.methods.triangle);
    spec[RT_SPEC_SPHERE_METHOD] = uint32_t(scene.methods.sphere);
    spec[RT_SPEC_CYLINDER_METHOD] = uint32_t(scene.methods.cylinder);
    spec[RT_SPEC_OFFSET_METHOD] = uint32_t(scene.methods.offset);
    spec[RT_SPEC_COUNT_RAYS] = options.countRays ? 1u : 0u;
    spec[RT_SPEC_USE_BVH] = useBvh ? 1u : 0u;
    spec[RT_SPEC_SPECIALIZED] = options.specialize ? 1u : 0u;
    spec[RT_SPEC_WRITE_AOVS] = options.writeAovs ? 1u : 0u;
    // No transparent material: the mirror chain's single loop, without the ray stack.
    spec[RT_SPEC_TRANSPARENT] = anyTransparent ? 1u : 0u;
    // min_weight 0 traces every child: the weight test compiles away (it cost 3 % on the showcase).
    spec[RT_SPEC_PRUNE_BY_WEIGHT] = scene.render.minWeight > 0.0f ? 1u : 0u;
    return spec;
}

}  // namespace

GpuScene packScene(const Scene& given, const PackOptions& options) {
    const Scene scene = eyeRelativeSettings(given);  // primitives are moved as they are packed
    GpuScene out;
    out.width = uint32_t(scene.render.width);
    out.height = uint32_t(scene.render.height);
    out.precision = scene.methods.precision;

    bool anyReflective = false, anyTransparent = false;
    for (const Material& m : scene.materials) {
        anyReflective = anyReflective || m.reflectivity > 0.0f;
        anyTransparent = anyTransparent || m.transparency > 0.0f;
    }
    const uint32_t depth = anyReflective || anyTransparent ? uint32_t(scene.render.maxDepth) : 0u;
    out.frame = frameOf(scene, depth);
    packArrays(given, scene, out);
    out.frame.sceneCounts = {uint32_t(out.spheres.size()), uint32_t(out.triangles.size()),
                             uint32_t(out.cylinders.size()), uint32_t(out.lights.size())};

    const bool useBvh = chooseAccel(given, options.accel) == Accel::Bvh;
    if (useBvh) buildAcceleration(out);
    out.specialization = sceneSpecialization(scene, out, options, useBvh, anyTransparent);
    return out;
}

std::string describeSpecialization(const GpuScene& g) {
    const Specialization& s = g.specialization;
    std::ostringstream os;
    os << "spheres=" << s[RT_SPEC_SPHERE_COUNT] << " triangles=" << s[RT_SPEC_TRIANGLE_COUNT]
       << " cylinders=" << s[RT_SPEC_CYLINDER_COUNT] << " lights=" << s[RT_SPEC_LIGHT_COUNT]
       << " depth=" << s[RT_SPEC_MAX_DEPTH] << " accel=" << (s[RT_SPEC_USE_BVH] ? "bvh" : "none")
       << " triangle=" << toString(TriangleMethod(s[RT_SPEC_TRIANGLE_METHOD]))
       << " sphere=" << toString(SphereMethod(s[RT_SPEC_SPHERE_METHOD]))
       << " cylinder=" << toString(CylinderMethod(s[RT_SPEC_CYLINDER_METHOD]))
       << " offset=" << toString(OffsetMethod(s[RT_SPEC_OFFSET_METHOD]))
       << " precision=" << toString(g.precision);
    if (s[RT_SPEC_USE_BVH]) os << " bvh_nodes=" << g.bvhNodes.size() << " bvh_depth=" << g.bvhDepth;
    if (!s[RT_SPEC_SPECIALIZED]) os << " (general kernel)";
    return os.str();
}

}  // namespace rt
