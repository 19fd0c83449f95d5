#version 460
// The Whitted render kernel: one invocation per pixel of the current tile (or
// of a list of pixels). Camera rays (N x N per pixel when anti-aliasing),
// nearest hits by the flat loop or the BVH (lib/trace.glsl), Phong with shadow
// feelers, and the ray tree: a mirror chain as an iterative loop, or, when a
// material transmits, reflected and refracted children on an explicit stack.
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_arithmetic : require
#extension GL_KHR_shader_subgroup_basic : require
#extension GL_EXT_control_flow_attributes : require
#extension GL_EXT_samplerless_texture_functions : require

#include "host_device.h"
#include "lib/real.glsl"
#include "lib/ray.glsl"
#include "lib/camera.glsl"
#include "lib/shading.glsl"

layout(local_size_x = RT_WORKGROUP_X, local_size_y = RT_WORKGROUP_Y, local_size_z = 1) in;

layout(constant_id = RT_SPEC_SPHERE_COUNT) const uint SPHERE_COUNT = 0;
layout(constant_id = RT_SPEC_TRIANGLE_COUNT) const uint TRIANGLE_COUNT = 0;
layout(constant_id = RT_SPEC_CYLINDER_COUNT) const uint CYLINDER_COUNT = 0;
layout(constant_id = RT_SPEC_LIGHT_COUNT) const uint LIGHT_COUNT = 0;
layout(constant_id = RT_SPEC_MAX_DEPTH) const uint MAX_DEPTH = 0;
layout(constant_id = RT_SPEC_TRIANGLE_METHOD) const uint TRIANGLE_METHOD = RT_TRIANGLE_WATERTIGHT;
layout(constant_id = RT_SPEC_SPHERE_METHOD) const uint SPHERE_METHOD = RT_SPHERE_STABLE;
layout(constant_id = RT_SPEC_CYLINDER_METHOD) const uint CYLINDER_METHOD = RT_CYLINDER_ROBUST;
layout(constant_id = RT_SPEC_OFFSET_METHOD) const uint OFFSET_METHOD = RT_OFFSET_ERROR_BOUNDS;
layout(constant_id = RT_SPEC_COUNT_RAYS) const uint COUNT_RAYS = 0;
layout(constant_id = RT_SPEC_USE_BVH) const uint USE_BVH = 0;
layout(constant_id = RT_SPEC_SPECIALIZED) const uint SPECIALIZED = 1;
layout(constant_id = RT_SPEC_WRITE_AOVS) const uint WRITE_AOVS = 0;
layout(constant_id = RT_SPEC_TRANSPARENT) const uint TRANSPARENT = 0;
layout(constant_id = RT_SPEC_SAMPLES) const uint SAMPLES = 1;
layout(constant_id = RT_SPEC_LISTED) const uint LISTED = 0;
layout(constant_id = RT_SPEC_PRUNE_BY_WEIGHT) const uint PRUNE_BY_WEIGHT = 0;
layout(constant_id = RT_SPEC_COUNT_PROGRESS) const uint COUNT_PROGRESS = 0;

layout(std140, binding = RT_BINDING_FRAME) uniform FrameBlock { FrameParams frame; };
layout(binding = RT_BINDING_SPHERES) uniform textureBuffer sphereTexels;
layout(binding = RT_BINDING_TRIANGLES) uniform textureBuffer triangleTexels;
layout(binding = RT_BINDING_CYLINDERS) uniform textureBuffer cylinderTexels;
layout(binding = RT_BINDING_MATERIALS) uniform textureBuffer materialTexels;
layout(binding = RT_BINDING_LIGHTS) uniform textureBuffer lightTexels;
layout(std430, binding = RT_BINDING_OUTPUT) writeonly buffer OutputBlock { vec4 pixels[]; };
layout(std430, binding = RT_BINDING_COUNTERS) buffer CounterBlock { RayCounters counters; };
layout(binding = RT_BINDING_BVH_NODES) uniform textureBuffer bvhNodeTexels;
layout(binding = RT_BINDING_BVH_PRIMS) uniform textureBuffer bvhLeafTexels;
layout(binding = RT_BINDING_NORMALS) uniform textureBuffer normalTexels;
layout(std430, binding = RT_BINDING_AOVS) writeonly buffer AovBlock { vec4 aovs[]; };
layout(std430, binding = RT_BINDING_PIXEL_LIST) readonly buffer PixelListBlock { uint pixelList[]; };
layout(push_constant) uniform TileBlock { TileParams tile; };

// Texel k of element i of a scene array (host_device.h, RT_TEXELS_*).
vec4 texel(textureBuffer array, uint texelsPerElement, uint i, uint k) {
    return texelFetch(array, int(texelsPerElement * i + k));
}
uint texelUint(textureBuffer array, uint texelsPerElement, uint i, uint k) {
    return floatBitsToUint(texel(array, texelsPerElement, i, k).x);
}

vec4 sphereCenterRadius(uint i) { return texel(sphereTexels, RT_TEXELS_SPHERE, i, 0); }
uint sphereMaterial(uint i) { return texelUint(sphereTexels, RT_TEXELS_SPHERE, i, 1); }
vec4 triangleVertex(uint i, uint k) { return texel(triangleTexels, RT_TEXELS_TRIANGLE, i, k); }
uvec2 triangleMaterialNormals(uint i) { return floatBitsToUint(texel(triangleTexels, RT_TEXELS_TRIANGLE, i, 3).xy); }
vec4 cylinderBaseRadius(uint i) { return texel(cylinderTexels, RT_TEXELS_CYLINDER, i, 0); }
vec4 cylinderTopCaps(uint i) { return texel(cylinderTexels, RT_TEXELS_CYLINDER, i, 1); }
uint cylinderMaterial(uint i) { return texelUint(cylinderTexels, RT_TEXELS_CYLINDER, i, 2); }
vec3 vertexNormal(uint i, uint k) { return texel(normalTexels, RT_TEXELS_VERTEX_NORMALS, i, k).xyz; }
vec3 lightPosition(uint i) { return texel(lightTexels, RT_TEXELS_LIGHT, i, 0).xyz; }
vec3 lightIntensity(uint i) { return texel(lightTexels, RT_TEXELS_LIGHT, i, 1).rgb; }
GpuMaterial material(uint i) {
    GpuMaterial m;
    m.kaShininess = texel(materialTexels, RT_TEXELS_MATERIAL, i, 0);
    m.kdReflectivity = texel(materialTexels, RT_TEXELS_MATERIAL, i, 1);
    m.ks = texel(materialTexels, RT_TEXELS_MATERIAL, i, 2);
    m.transmission = TRANSPARENT != 0 ? texel(materialTexels, RT_TEXELS_MATERIAL, i, 3) : vec4(0.0);
    return m;
}
vec4 bvh4Texel(uint i, uint k) { return texel(bvhNodeTexels, RT_TEXELS_BVH4_QUANTIZED_NODE, i, k); }
vec4 bvhLeafEntry(uint k, uint t) { return texel(bvhLeafTexels, RT_TEXELS_BVH_LEAF_ENTRY, k, t); }

// The specialized kernel sees the scene's counts and depth as constants; the
// general kernel (for measuring what specialization gains) reads them.
uint sphereCount() { return SPECIALIZED != 0 ? SPHERE_COUNT : frame.sceneCounts.x; }
uint triangleCount() { return SPECIALIZED != 0 ? TRIANGLE_COUNT : frame.sceneCounts.y; }
uint cylinderCount() { return SPECIALIZED != 0 ? CYLINDER_COUNT : frame.sceneCounts.z; }
uint lightCount() { return SPECIALIZED != 0 ? LIGHT_COUNT : frame.sceneCounts.w; }
uint maxDepth() { return SPECIALIZED != 0 ? MAX_DEPTH : frame.treeDepth.x; }

#include "lib/trace.glsl"
#include "lib/spawn.glsl"
#include "lib/ray_stack.glsl"
#include "lib/direct_light.glsl"

// Rays traced by this invocation, by kind.
uint primaryRays = 0, shadowRays = 0, reflectionRays = 0, refractionRays = 0;

const uint NO_AOV = 0xFFFFFFFFu;

// What a ray sees at its nearest hit, before any child ray.
struct Shaded {
    SurfaceSample geometry;
    rvec3 n;          // unit geometric normal facing the incoming ray
    vec3 nf;          // unit shading normal on the same side
    GpuMaterial m;
    vec3 local;       // ambient plus the lights that reach the point
};

// Phong at the hit with one shadow feeler per light above the horizon; writes
// the AOVs of pixel aovPixel unless it is NO_AOV.
Shaded shadeHit(Ray ray, SceneHit hit, uint aovPixel) {
    Shaded sh;
    SurfacePoint surface = surfacePoint(ray, hit);
    sh.geometry = surface.geometry;
    rvec3 p = surface.geometry.p;
    sh.n = normalize(surface.geometry.n);
    sh.m = material(surface.material);
    // Shading uses the smooth normal where there is one, on the viewer's side.
    sh.nf = vec3(sh.n);
    if (surface.shadingN != vec3(0.0))
        sh.nf = dot(surface.shadingN, sh.nf) >= 0.0 ? surface.shadingN : -surface.shadingN;
    vec3 v = -normalize(vec3(ray.dir));
    if (WRITE_AOVS != 0 && aovPixel != NO_AOV) {
        float eyeDistance = float(distance(p, rvec3(frame.eye.xyz)));
        aovs[RT_AOV_VEC4S * aovPixel + RT_AOV_NORMAL_DEPTH] = vec4(vec3(sh.n), eyeDistance);
        aovs[RT_AOV_VEC4S * aovPixel + RT_AOV_ALBEDO] = vec4(sh.m.kdReflectivity.rgb, 0.0);
    }

    sh.local = ambientTerm(sh.m.kaShininess.rgb, frame.ambient.rgb);
    addDirectLight(sh.geometry, sh.n, sh.nf, v, sh.m, real(frame.offsetParams.x), sh.local, shadowRays);
    return sh;
}

// Whether a child of weight factor k is traced from a node of path weight w at
// depth d: k > 0, d below the maximum depth, and the child's path weight at
// least render.min_weight.
bool traceChild(float k, float w, uint depth) {
    return k > 0.0 && depth < maxDepth() && (PRUNE_BY_WEIGHT == 0 || w * k >= frame.treeParams.x);
}

// The colour a camera ray sees through its ray tree (Whitted 1980):
// colour(ray) = local + kr·colour(reflected) + kt·colour(refracted), each
// child traced only when traceChild allows it. One loop follows the mirror
// child at once; a refracted child waits on the stack (lib/ray_stack.glsl)
// until the branch it starts is the next to walk. Without a transparent
// material (TRANSPARENT = 0) the stack code compiles away and this is the
// plain mirror chain, with one copy of the traversal: llvmpipe inlines every
// call site, dead or not, before it folds specialization constants, so each
// extra call of traceScene costs pipeline-compile time.
vec3 radiance(Ray ray, uint aovPixel) {
    vec3 color = vec3(0.0);
    float weight = 1.0;
    uint depth = 0;
    real epsilon = real(frame.offsetParams.x);
    rayStackSize = 0;
    while (true) {
        SceneHit hit;
        bool more;
        if (!traceScene(ray, real(0), REAL_MAX, hit)) {
            color += weight * frame.background.rgb;
            more = false;
        } else {
            Shaded sh = shadeHit(ray, hit, depth == 0 ? aovPixel : NO_AOV);
            color += weight * sh.local;
            float kr = sh.m.kdReflectivity.w;
            if (TRANSPARENT != 0) {
                float kt = sh.m.transmission.x;
                if (traceChild(kt, weight, depth)) {
                    pushRay(refractedRay(OFFSET_METHOD, ray, sh.geometry, sh.n, rvec3(sh.nf), real(sh.m.transmission.y),
                                         epsilon),
                            weight * kt, depth + 1);
                    ++refractionRays;
                }
            }
            more = traceChild(kr, weight, depth);
            if (more) {
                weight *= kr;
                ++depth;
                ray = reflectedRay(OFFSET_METHOD, ray, sh.geometry, sh.n, rvec3(sh.nf), epsilon);
                ++reflectionRays;
            }
        }
        if (!more) {
            if (TRANSPARENT == 0 || rayStackSize == 0) break;
            PendingRay pending = popRay();
            ray = pending.ray;
            weight = pending.weight;
            depth = pending.depth;
        }
    }
    return color;
}

// The camera ray through the centre of pixel `pixel` of an image of `size` pixels.
Ray cameraRay(uvec2 pixel, uvec2 size) {
    Ray ray;
    ray.origin = rvec3(frame.eye.xyz);
    ray.dir = rvec3(primaryRayDirection(pixel, size, frame.forward.xyz, frame.rightScaled.xyz, frame.upScaled.xyz));
    ++primaryRays;
    return ray;
}

// Adds a count to a 64-bit counter of RayCounters: the low word, and one
// carried into the high word when the addition wraps.
#define ADD_COUNT(kind, count)                                  \
    {                                                           \
        uint before = atomicAdd(counters.kind, count);          \
        if (before + (count) < before) atomicAdd(counters.kind##High, 1u); \
    }

// The pixel this invocation renders, in tile coordinates. llvmpipe gives each
// of its threads one contiguous run of workgroup ids, so in id order a thread
// could get all the sky and another all the geometry (one tile for the whole
// showcase took 25 % longer than four). Workgroup rows are therefore spread
// over the tile by a stride coprime with the row count: every run of ids
// covers the whole tile.
uvec2 tilePixel() {
    uint blockRow = (gl_WorkGroupID.y * tile.rowStride) % gl_NumWorkGroups.y;
    return uvec2(gl_WorkGroupID.x, blockRow) * gl_WorkGroupSize.xy + gl_LocalInvocationID.xy;
}

// One invocation traces one camera ray: a pixel's centre, or with SAMPLES = N
// one sample (a, b) of it, the camera ray of pixel (N·i + a, N·j + b) of the
// N-times larger image; the host averages a pixel's N² sample colours. (One
// sample per invocation, not a loop over them: llvmpipe of Mesa 22.3 stops
// every loop of an invocation once their iterations together reach its limit
// (kLlvmpipeLoopIterations, host/pack/buffer_plan.h), which N² whole ray trees
// per invocation exceed.)
void main() {
    const uint samplesPerPixel = SAMPLES * SAMPLES;
    uint outputIndex;  // of this invocation's sample in the tile's output
    uvec2 pixel;       // in the full image
    uvec2 sampleOffset;
    uint aovPixel = NO_AOV;
    bool rendered;
    if (LISTED != 0) {
        // Samples k·N² … k·N² + N² − 1 belong to listed pixel k, a fastest.
        outputIndex = gl_WorkGroupID.x * (RT_WORKGROUP_X * RT_WORKGROUP_Y) + gl_LocalInvocationIndex;
        rendered = outputIndex < tile.size.x * samplesPerPixel;
        uint listed = rendered ? pixelList[outputIndex / samplesPerPixel] : 0u;
        pixel = uvec2(listed % frame.imageSize.x, listed / frame.imageSize.x);
        uint j = outputIndex % samplesPerPixel;
        sampleOffset = uvec2(j % SAMPLES, j / SAMPLES);
    } else {
        uvec2 local = tilePixel();  // in samples of the tile
        rendered = local.x < tile.size.x * SAMPLES && local.y < tile.size.y * SAMPLES;
        outputIndex = local.y * (tile.size.x * SAMPLES) + local.x;
        pixel = tile.origin + local / SAMPLES;
        sampleOffset = local % SAMPLES;
        if (sampleOffset == uvec2(0)) aovPixel = (local.y / SAMPLES) * tile.size.x + local.x / SAMPLES;
    }

    if (rendered) {
        if (WRITE_AOVS != 0 && aovPixel != NO_AOV) {
            aovs[RT_AOV_VEC4S * aovPixel + RT_AOV_NORMAL_DEPTH] = vec4(0.0);
            aovs[RT_AOV_VEC4S * aovPixel + RT_AOV_ALBEDO] = vec4(0.0);
        }
        // AOVs come from centre rays only: a kernel with SAMPLES > 1 writes none
        // (the host takes them from a pass of centre rays).
        Ray ray = SAMPLES == 1 ? cameraRay(pixel, frame.imageSize.xy)
                               : cameraRay(pixel * SAMPLES + sampleOffset, frame.imageSize.xy * SAMPLES);
        pixels[outputIndex] = vec4(radiance(ray, aovPixel), 1.0);
    }

    // llvmpipe of Mesa 22.3 runs each loop of an invocation only while the
    // iterations of all of them together stay below its limit
    // (kLlvmpipeLoopIterations), and then ends every loop after one pass, silently. A loop that must run twice tells whether that happened.
    // The flat path's loops are bounded on the host (flatLoopIterations), so
    // only the BVH walk, which has no such bound, pays for the check (it cost
    // the flat showcase 10 %).
    if (USE_BVH != 0) {
        uint passes = 0;
        [[dont_unroll]] for (uint k = 0; k < 2u + frame.treeDepth.y; ++k) ++passes;  // treeDepth.y is 0
        // Counted for camera rays only: llvmpipe cuts the whole SIMD batch,
        // lanes outside the image included (a 1x1 image reported 8).
        if (passes != 2u && rendered) atomicAdd(counters.truncated, 1u);
    }

    // The host reads this while the tile renders, to move a progress bar in
    // steps finer than a tile without cutting the image into more tiles.
    if (COUNT_PROGRESS != 0 && subgroupElect()) atomicAdd(counters.finished, gl_SubgroupSize);

    if (COUNT_RAYS != 0) {
        // One atomic per subgroup rather than per invocation.
        uvec4 sums = subgroupAdd(uvec4(primaryRays, shadowRays, reflectionRays, refractionRays));
        if (subgroupElect()) {
            ADD_COUNT(primary, sums.x)
            ADD_COUNT(shadow, sums.y)
            ADD_COUNT(reflection, sums.z)
            ADD_COUNT(refraction, sums.w)
        }
    }
}
