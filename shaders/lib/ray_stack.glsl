// The pending rays of a ray tree (Whitted 1980: a hit spawns a reflected and a
// refracted child), walked depth first with an explicit stack since GLSL has
// no recursion. Private to each invocation.
#ifndef RT_RAY_STACK_GLSL
#define RT_RAY_STACK_GLSL
#include "../host_device.h"
#include "ray.glsl"

struct PendingRay {
    Ray ray;
    float weight;  // path weight: the product of the kr / kt factors from the camera
    uint depth;    // 0 for the camera ray
};

PendingRay rayStack[RT_RAY_STACK_SIZE];
uint rayStackSize = 0;

void pushRay(Ray ray, float weight, uint depth) {
    rayStack[rayStackSize].ray = ray;
    rayStack[rayStackSize].weight = weight;
    rayStack[rayStackSize].depth = depth;
    ++rayStackSize;
}

PendingRay popRay() {
    --rayStackSize;
    return rayStack[rayStackSize];
}

#endif
