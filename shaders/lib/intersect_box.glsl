// Ray/axis-aligned box test for BVH traversal.
#ifndef RT_INTERSECT_BOX_GLSL
#define RT_INTERSECT_BOX_GLSL
#include "real.glsl"

// 1/d with zero components replaced by ±1e30-ish reciprocals, so that
// (bound - origin) * invDir never forms 0 * inf = NaN for a ray lying in a slab plane.
rvec3 safeInverseDirection(rvec3 d) {
    const real tiny = real(1e-30);
    return rvec3(abs(d.x) > tiny ? real(1) / d.x : (d.x >= real(0) ? real(1) / tiny : real(-1) / tiny),
                 abs(d.y) > tiny ? real(1) / d.y : (d.y >= real(0) ? real(1) / tiny : real(-1) / tiny),
                 abs(d.z) > tiny ? real(1) / d.z : (d.z >= real(0) ? real(1) / tiny : real(-1) / tiny));
}

// 1 + 2γ(3) in float (Ize 2013): the margin by which box distances may exceed
// the distances of the primitives inside.
const real BOX_DISTANCE_MARGIN = real(1.0000003576);

// The slab test (Kay & Kajiya 1986; Williams et al., "An Efficient and
// Robust Ray-Box Intersection Algorithm", JGT 2005):
// 1. Entry and exit distance per axis from the precomputed reciprocal direction.
// 2. The ray overlaps the box where the latest entry precedes the earliest exit.
// 3. The exit is scaled by 1 + 2γ(3) (Ize, "Robust BVH Ray Traversal", JCGT
//    2013) so rounding never culls a box the ray touches; equal distances count
//    as overlapping, so a hit exactly at tMax is still found (nearest-hit ties).
// Four boxes at once, box c in component c of the six bound vectors (a node of
// the 4-wide BVH); tEnter receives each box's entry distance.
bvec4 intersectAabb4(rvec3 origin, rvec3 invDir, rvec4 minX, rvec4 minY, rvec4 minZ, rvec4 maxX, rvec4 maxY,
                     rvec4 maxZ, real tMin, real tMax, out rvec4 tEnter) {
    rvec4 t0x = (minX - origin.x) * invDir.x, t1x = (maxX - origin.x) * invDir.x;
    rvec4 t0y = (minY - origin.y) * invDir.y, t1y = (maxY - origin.y) * invDir.y;
    rvec4 t0z = (minZ - origin.z) * invDir.z, t1z = (maxZ - origin.z) * invDir.z;
    rvec4 nearX = min(t0x, t1x), nearY = min(t0y, t1y), nearZ = min(t0z, t1z);
    rvec4 farX = max(t0x, t1x), farY = max(t0y, t1y), farZ = max(t0z, t1z);
    tEnter = max(rvec4(tMin), max(max(nearX, nearY), nearZ));
    rvec4 tExit = min(rvec4(tMax), min(min(farX, farY), farZ)) * BOX_DISTANCE_MARGIN;
    return lessThanEqual(tEnter, tExit);
}

#endif
