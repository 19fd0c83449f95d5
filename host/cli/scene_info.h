// What `raytrace info` reports about a scene: counts and the axis-aligned
// bounds of its geometry, computed from the primitives themselves.
#pragma once

#include <string>

#include "bounds.h"
#include "scene.h"

namespace rt {

// Multi-line report: camera, image size, counts, bounds.
std::string sceneInfoText(const std::string& file, const Scene& scene);

}  // namespace rt
