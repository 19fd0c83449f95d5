// Axis-aligned boxes and the exact box of each primitive kind: the one place
// a primitive's extent is worked out. `raytrace info` reports them as they
// are; the BVH (host/pack/bvh.h) rounds them outwards for the kernel's float
// box tests.
#pragma once

#include <limits>

#include "scene.h"

namespace rt {

// Empty (lo > hi) until something grows it.
struct Aabb {
    vec3 lo{std::numeric_limits<float>::infinity()};
    vec3 hi{-std::numeric_limits<float>::infinity()};
    void grow(const Aabb& b);
    void grow(const vec3& p);
    float surfaceArea() const;
    bool empty() const { return !(lo.x <= hi.x); }
};

// centre ± radius.
Aabb exactBounds(const Sphere& s);
// min and max of the vertices.
Aabb exactBounds(const Triangle& t);
// The union of the two end disks' boxes: a disk of radius r around the unit
// axis a extends r * sqrt(1 - a_i^2) along world axis i (Quilez, "Bounding
// box of a cylinder", iquilezles.org). A zero-length cylinder (a warning, not
// an error) has no axis: its box is the radius all round.
Aabb exactBounds(const Cylinder& c);

// Every sphere, triangle and cylinder of the scene; empty when it has none.
Aabb sceneBounds(const Scene& scene);

}  // namespace rt
