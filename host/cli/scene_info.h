// What `raytrace info` reports about a scene: counts and the axis-aligned
// bounds of its geometry, computed from the primitives themselves.
#pragma once

#include <string>

#include "scene.h"

namespace rt {

struct Bounds {
    point3 lo{0.0f}, hi{0.0f};
    bool empty = true;
};

// Exact bounds of every sphere, triangle and cylinder (caps or not).
Bounds sceneBounds(const Scene& scene);

// Multi-line report: camera, image size, counts, bounds.
std::string sceneInfoText(const std::string& file, const Scene& scene);

}  // namespace rt
