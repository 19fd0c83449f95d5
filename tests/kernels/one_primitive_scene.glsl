// A scene of one primitive behind the accessors lib/trace.glsl declares, so
// that a query kernel traces it with the renderer's own dispatch, zero-area
// rule and surface code. The primitive's geometry is in its packed layout
// (host/pack: packSphere, packTriangle, packCylinder); a kernel sets
// gPrimitive before each trace. The including kernel defines the method
// constants trace.glsl reads before including this file.
#ifndef RT_ONE_PRIMITIVE_SCENE_GLSL
#define RT_ONE_PRIMITIVE_SCENE_GLSL

#define USE_BVH 0

struct OnePrimitive {
    uint kind;  // RT_PRIM_*; RT_PRIM_NONE: an empty scene
    vec4 a;     // sphere centre+radius | triangle v0, w zero-area flags | cylinder base+radius
    vec4 b;     // triangle v1 | cylinder top, w 1 = caps
    vec4 c;     // triangle v2
};
OnePrimitive gPrimitive;

uint sphereCount() { return gPrimitive.kind == RT_PRIM_SPHERE ? 1u : 0u; }
uint triangleCount() { return gPrimitive.kind == RT_PRIM_TRIANGLE ? 1u : 0u; }
uint cylinderCount() { return gPrimitive.kind == RT_PRIM_CYLINDER ? 1u : 0u; }
vec4 sphereCenterRadius(uint i) { return gPrimitive.a; }
uint sphereMaterial(uint i) { return 0u; }
vec4 triangleVertex(uint i, uint k) { return k == 0u ? gPrimitive.a : k == 1u ? gPrimitive.b : gPrimitive.c; }
uvec2 triangleMaterialNormals(uint i) { return uvec2(0u); }  // flat
vec4 cylinderBaseRadius(uint i) { return gPrimitive.a; }
vec4 cylinderTopCaps(uint i) { return gPrimitive.b; }
uint cylinderMaterial(uint i) { return 0u; }
vec3 vertexNormal(uint i, uint k) { return vec3(0.0); }
vec4 bvh4Texel(uint i, uint k) { return vec4(0.0); }      // no BVH (USE_BVH 0)
vec4 bvhLeafEntry(uint k, uint t) { return vec4(0.0); }

OnePrimitive onePrimitive(uint kind, vec4 a, vec4 b, vec4 c) {
    OnePrimitive p;
    p.kind = kind;
    p.a = a;
    p.b = b;
    p.c = c;
    return p;
}

#endif
