#version 460
// Reads one element of every shared struct through the renderer's own
// declarations and writes each field's bits, in declaration order, so the
// C++ side can compare them with what it uploaded.
#extension GL_GOOGLE_include_directive : require
#include "host_device.h"

layout(local_size_x = 1) in;
layout(std140, binding = 0) uniform FrameBlock { FrameParams frame; };
layout(std430, binding = 1) readonly buffer SphereBlock { GpuSphere spheres[]; };
layout(std430, binding = 2) readonly buffer TriangleBlock { GpuTriangle triangles[]; };
layout(std430, binding = 3) readonly buffer CylinderBlock { GpuCylinder cylinders[]; };
layout(std430, binding = 4) readonly buffer MaterialBlock { GpuMaterial materials[]; };
layout(std430, binding = 5) readonly buffer LightBlock { GpuLight lights[]; };
layout(std430, binding = 6) readonly buffer NodeBlock { GpuBvh4QuantizedNode nodes[]; };
layout(std430, binding = 7) readonly buffer NormalBlock { GpuVertexNormals normals[]; };
layout(std430, binding = 8) writeonly buffer Out { uint words[]; };

uint n = 0;
void put(vec4 v) { words[n++] = floatBitsToUint(v.x); words[n++] = floatBitsToUint(v.y);
                   words[n++] = floatBitsToUint(v.z); words[n++] = floatBitsToUint(v.w); }
void put(uvec4 v) { words[n++] = v.x; words[n++] = v.y; words[n++] = v.z; words[n++] = v.w; }
void put(uint v) { words[n++] = v; }

void main() {
    // Element 1, not 0, so the array stride is checked too.
    put(frame.eye); put(frame.forward); put(frame.rightScaled); put(frame.upScaled);
    put(frame.background); put(frame.ambient); put(frame.offsetParams); put(frame.treeParams);
    put(frame.imageSize); put(frame.treeDepth); put(frame.sceneCounts);
    put(spheres[1].centerRadius); put(spheres[1].material);
    put(triangles[1].v0); put(triangles[1].v1); put(triangles[1].v2); put(triangles[1].material);
    put(triangles[1].normals);
    put(cylinders[1].baseRadius); put(cylinders[1].topCaps); put(cylinders[1].material);
    put(materials[1].kaShininess); put(materials[1].kdReflectivity); put(materials[1].ks);
    put(materials[1].transmission);
    put(lights[1].position); put(lights[1].intensity);
    put(nodes[1].originScaleX); put(nodes[1].planesMin); put(nodes[1].planesMax); put(nodes[1].child);
    put(normals[1].n0); put(normals[1].n1); put(normals[1].n2);
}
