#include "scene_info.h"

#include <cmath>
#include <sstream>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

namespace rt {
namespace {

void include(Bounds& b, const point3& lo, const point3& hi) {
    b.lo = b.empty ? lo : glm::min(b.lo, lo);
    b.hi = b.empty ? hi : glm::max(b.hi, hi);
    b.empty = false;
}

// A disk of radius r around the unit axis a extends r * sqrt(1 - a_i^2) along
// world axis i; a finite cylinder's box is the union of its two end disks'
// boxes (Quilez, "Bounding box of a cylinder", iquilezles.org).
void includeCylinder(Bounds& b, const Cylinder& c) {
    if (c.base == c.top) {  // zero length (a warning, not an error): no axis, bound the radius all round
        include(b, c.base - c.radius, c.base + c.radius);
        return;
    }
    vec3 axis = glm::normalize(c.top - c.base);
    vec3 extent = c.radius * glm::sqrt(glm::max(vec3(0.0f), vec3(1.0f) - axis * axis));
    include(b, glm::min(c.base, c.top) - extent, glm::max(c.base, c.top) + extent);
}

std::string triple(const vec3& v) {
    std::ostringstream os;
    os << "[" << v.x << ", " << v.y << ", " << v.z << "]";
    return os.str();
}

}  // namespace

Bounds sceneBounds(const Scene& scene) {
    Bounds b;
    for (const Sphere& s : scene.spheres) include(b, s.center - s.radius, s.center + s.radius);
    for (const Triangle& t : scene.triangles)
        include(b, glm::min(t.v0, glm::min(t.v1, t.v2)), glm::max(t.v0, glm::max(t.v1, t.v2)));
    for (const Cylinder& c : scene.cylinders) includeCylinder(b, c);
    return b;
}

std::string sceneInfoText(const std::string& file, const Scene& scene) {
    Bounds b = sceneBounds(scene);
    std::ostringstream os;
    os << "scene      " << file << "\n"
       << "image      " << scene.render.width << "x" << scene.render.height << ", max_depth "
       << scene.render.maxDepth << "\n"
       << "camera     eye " << triple(scene.camera.eye) << ", look_at " << triple(scene.camera.lookAt)
       << ", fov_y_deg " << scene.camera.fovYDeg << "\n"
       << "spheres    " << scene.spheres.size() << "\n"
       << "triangles  " << scene.triangles.size() << "\n"
       << "cylinders  " << scene.cylinders.size() << "\n"
       << "lights     " << scene.lights.size() << "\n"
       << "materials  " << scene.materials.size() << "\n"
       << "bounds     ";
    if (b.empty) os << "empty\n";
    else os << "min " << triple(b.lo) << ", max " << triple(b.hi) << "\n";
    return os.str();
}

}  // namespace rt
