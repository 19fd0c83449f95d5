#include "scene_info.h"

#include <sstream>

namespace rt {
namespace {

std::string triple(const vec3& v) {
    std::ostringstream os;
    os << "[" << v.x << ", " << v.y << ", " << v.z << "]";
    return os.str();
}

}  // namespace

std::string sceneInfoText(const std::string& file, const Scene& scene) {
    Aabb b = sceneBounds(scene);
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
       << "materials  " << scene.materials.size() << "\n";
    for (const Material& m : scene.materials)
        if (!m.file.empty()) os << "  from " << m.file << ": " << m.name << "\n";
    os << "bounds     ";
    if (b.empty()) os << "empty\n";
    else os << "min " << triple(b.lo) << ", max " << triple(b.hi) << "\n";
    return os.str();
}

}  // namespace rt
