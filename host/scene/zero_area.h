// Whether a triangle has no interior: its edge cross product (v1 - v0) x
// (v2 - v0) is exactly zero, evaluated operation by operation as the kernel's
// two builds would (float32 and float64 of the float vertices). The host
// decides it once per triangle and passes the verdict to the kernel (GpuTriangle
// v0.w), which then skips the cross product in every ray/triangle test; the
// scene loader warns about the same triangles.
#pragma once

#include "scene.h"

namespace rt {

bool zeroAreaInFloat32(const Triangle& t);
bool zeroAreaInFloat64(const Triangle& t);

}  // namespace rt
