#include "bounds.h"

#include <glm/common.hpp>
#include <glm/geometric.hpp>

namespace rt {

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

Aabb exactBounds(const Sphere& s) { return {s.center - s.radius, s.center + s.radius}; }

Aabb exactBounds(const Triangle& t) {
    Aabb b;
    b.grow(t.v0);
    b.grow(t.v1);
    b.grow(t.v2);
    return b;
}

Aabb exactBounds(const Cylinder& c) {
    vec3 axis = c.top - c.base;
    float len2 = glm::dot(axis, axis);
    vec3 a2 = len2 > 0.0f ? axis * axis / len2 : vec3(0.0f);
    vec3 extent = c.radius * glm::sqrt(glm::max(vec3(0.0f), 1.0f - a2));
    return {glm::min(c.base, c.top) - extent, glm::max(c.base, c.top) + extent};
}

Aabb sceneBounds(const Scene& scene) {
    Aabb b;
    for (const Sphere& s : scene.spheres) b.grow(exactBounds(s));
    for (const Triangle& t : scene.triangles) b.grow(exactBounds(t));
    for (const Cylinder& c : scene.cylinders) b.grow(exactBounds(c));
    return b;
}

}  // namespace rt
