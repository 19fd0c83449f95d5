// The validated, in-memory scene: plain C++ values, no JSON and no Vulkan.
// Everything downstream (GPU packing, specialization, export tools) reads only this.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

namespace rt {

using point3 = glm::vec3;
using vec3 = glm::vec3;
using color = glm::vec3;

struct Camera {
    point3 eye{0.0f, 0.0f, 0.0f};
    point3 lookAt{0.0f, 0.0f, 1.0f};
    vec3 up{0.0f, 1.0f, 0.0f};
    float fovYDeg = 45.0f;  // full vertical field of view, degrees
};

// Image size limits: large enough for any print, small enough that a vec4
// float framebuffer (16 bytes per pixel) stays within 4 GiB. The scene's
// render section and the command line's overrides both check them.
constexpr int kMaxImageSide = 16384;
constexpr uint32_t kMaxPixels = 1u << 28;
static_assert(uint64_t(kMaxImageSide) * kMaxImageSide <= kMaxPixels,
              "the per-side limit already bounds the pixel count");
constexpr int kMaxReflectionDepth = 64;  // render.max_depth; the kernel's ray stack is sized for it
constexpr int kMaxSamples = 16;          // render.samples: N x N camera rays per pixel at most

struct RenderSettings {
    int width = 640;
    int height = 480;
    int maxDepth = 5;  // depth of the ray tree (reflected and refracted rays) below the camera ray; 0 = none
    float minWeight = 0.0f;  // no child ray whose path weight (product of kr, kt) is below it; 0 = trace all
    int samples = 1;         // N: each pixel is the mean of N x N camera rays
    std::optional<float> aaThreshold;  // adaptive: only pixels differing from a neighbour by more get N x N
    color background{0.0f, 0.0f, 0.0f};
    color ambient{1.0f, 1.0f, 1.0f};  // I_a
};

struct PointLight {
    point3 position{0.0f};
    color intensity{1.0f};
};

struct Material {
    std::string name;
    color ka{0.1f};
    color kd{0.7f};
    color ks{0.0f};
    float shininess = 32.0f;
    float reflectivity = 0.0f;  // kr in [0, 1]
    float transparency = 0.0f;  // kt in [0, 1]
    float ior = 1.5f;           // index of refraction against air (> 0)
    std::string file;  // the mesh file whose .mtl defined it ("file_materials"); empty for the scene's own
};

struct Sphere {
    point3 center{0.0f};
    float radius = 1.0f;
    uint32_t material = 0;  // index into Scene::materials
};

struct Triangle {
    point3 v0{0.0f}, v1{0.0f}, v2{0.0f};
    uint32_t material = 0;
    int32_t normals = -1;  // index into Scene::vertexNormals for smooth shading; -1 = geometric normal
};

// Unit normals at v0, v1, v2 of a smooth-shaded mesh triangle.
struct VertexNormals {
    vec3 n0{0.0f}, n1{0.0f}, n2{0.0f};
};

struct Cylinder {
    point3 base{0.0f};
    point3 top{0.0f, 1.0f, 0.0f};
    float radius = 1.0f;
    bool caps = true;
    uint32_t material = 0;
};

// Numerical method selection (docs/methods.md, "Numerical methods"). Each family keeps the
// assignment's baseline selectable; the defaults are the robust methods.
enum class TriangleMethod : uint32_t { Cramer = 0, MollerTrumbore = 1, Watertight = 2 };
enum class SphereMethod : uint32_t { Naive = 0, Stable = 1 };
enum class CylinderMethod : uint32_t { Basic = 0, Robust = 1 };
enum class OffsetMethod : uint32_t { Fixed = 0, Normal = 1, Scaled = 2, WachterBinder = 3, ErrorBounds = 4 };
enum class Precision : uint32_t { Float32 = 0, Float64 = 1 };

struct Methods {
    TriangleMethod triangle = TriangleMethod::Watertight;
    SphereMethod sphere = SphereMethod::Stable;
    CylinderMethod cylinder = CylinderMethod::Robust;
    OffsetMethod offset = OffsetMethod::ErrorBounds;
    float epsilon = 1e-4f;  // used by the fixed, normal and scaled offsets
    Precision precision = Precision::Float32;
};

struct Scene {
    Camera camera;
    RenderSettings render;
    Methods methods;
    std::vector<PointLight> lights;
    std::vector<Material> materials;
    std::vector<Sphere> spheres;
    std::vector<Triangle> triangles;  // meshes are expanded into triangles
    std::vector<VertexNormals> vertexNormals;
    std::vector<Cylinder> cylinders;
};

}  // namespace rt
