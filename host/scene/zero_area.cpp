#include "zero_area.h"

namespace rt {
namespace {

// GLSL's cross(a, b) = a.yzx * b.zxy - a.zxy * b.yzx, each product and
// difference rounded to T. This file is compiled with -ffp-contract=off, so
// no product is fused into a subtraction here either.
template <class T>
bool crossIsZero(T ax, T ay, T az, T bx, T by, T bz) {
    const T cx = ay * bz - az * by;
    const T cy = az * bx - ax * bz;
    const T cz = ax * by - ay * bx;
    return cx == T(0) && cy == T(0) && cz == T(0);
}

template <class T>
bool zeroArea(const Triangle& t) {
    const T ax = T(t.v1.x) - T(t.v0.x), ay = T(t.v1.y) - T(t.v0.y), az = T(t.v1.z) - T(t.v0.z);
    const T bx = T(t.v2.x) - T(t.v0.x), by = T(t.v2.y) - T(t.v0.y), bz = T(t.v2.z) - T(t.v0.z);
    return crossIsZero(ax, ay, az, bx, by, bz);
}

}  // namespace

bool zeroAreaInFloat32(const Triangle& t) { return zeroArea<float>(t); }
bool zeroAreaInFloat64(const Triangle& t) { return zeroArea<double>(t); }

}  // namespace rt
