// The shading point of a hit and the secondary rays leaving it, written again
// in C++ from the kernel's rules (shaders/lib/surface.glsl, spawn.glsl,
// offset.glsl) for the default methods only: the error-bounds offset
// (pbrt-v4 §6.8.6), spheres and cylinders refined onto their surface,
// triangle points from barycentrics. Floats throughout, as the float32 kernel.
#pragma once

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace embree_ref {

using glm::vec2;
using glm::vec3;

struct Ray {
    vec3 origin{0.0f};
    vec3 dir{0.0f};  // need not be unit length; t is in units of |dir|
};

enum class CylinderPart { Side = 0, BaseCap = 1, TopCap = 2 };

struct SurfaceSample {
    vec3 p{0.0f};       // the refined hit point
    vec3 n{0.0f};       // unnormalized geometric normal, facing the incoming ray
    vec3 pError{0.0f};  // |p_i - exact_i| <= pError_i
    bool outside = true;
};

SurfaceSample sphereSurface(const Ray& ray, float t, vec3 center, float radius);
SurfaceSample triangleSurface(const Ray& ray, vec3 v0, vec3 v1, vec3 v2, vec2 bary);
SurfaceSample cylinderSurface(const Ray& ray, float t, vec3 base, vec3 top, float radius, CylinderPart part);

// The origin every shadow feeler of a shading point starts from (n: unit
// geometric normal facing the incoming ray); the feeler reaches its light at t = 1.
vec3 feelerOrigin(const SurfaceSample& s, vec3 n);
Ray reflectedRay(const Ray& incoming, const SurfaceSample& s, vec3 n, vec3 ns);
Ray refractedRay(const Ray& incoming, const SurfaceSample& s, vec3 n, vec3 ns, float ior);

// Phong: ambient, and the diffuse plus specular term of one unblocked light.
vec3 phongDirectTerm(vec3 n, vec3 l, vec3 v, vec3 kd, vec3 ks, float shininess, vec3 intensity);

}  // namespace embree_ref
