// Spheres and capped cylinders as Embree user geometry: bounds, nearest-hit
// and occlusion callbacks for rays and packets of any width. The intersection
// math is the kernel's default pair, written again from the papers: the
// stable ray/sphere test (Haines et al., Ray Tracing Gems ch. 7) and the
// cross-product cylinder with independent cap planes (shaders/lib/intersect_cylinder.glsl).
#pragma once

#include <vector>

#include <embree3/rtcore.h>

#include "scene.h"

namespace embree_ref {

// A cylinder hit stores the part it hit (CylinderPart) in the hit's u.
RTCGeometry sphereGeometry(RTCDevice device, const std::vector<rt::Sphere>& spheres);
RTCGeometry cylinderGeometry(RTCDevice device, const std::vector<rt::Cylinder>& cylinders);

}  // namespace embree_ref
