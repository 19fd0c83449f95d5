#include "exact_predicates.h"

#include <cmath>

#include <glm/geometric.hpp>

namespace rt::stability {
namespace {

// Unit roundoff of double; the translations v - o add one rounding per
// coordinate and the triple product five more, so 16 u bounds the error
// of every term generously.
constexpr double kBoundFactor = 16.0 * 1.1102230246251565e-16;

double permanent(dvec3 a, dvec3 b, dvec3 c) {
    dvec3 aa = glm::abs(a), ab = glm::abs(b), ac = glm::abs(c);
    dvec3 crossAbs{aa.y * ab.z + aa.z * ab.y, aa.z * ab.x + aa.x * ab.z, aa.x * ab.y + aa.y * ab.x};
    return glm::dot(crossAbs, ac);
}

}  // namespace

Sign orientation(dvec3 a, dvec3 b, dvec3 c) {
    double det = glm::dot(glm::cross(a, b), c);
    double bound = kBoundFactor * permanent(a, b, c);
    if (det > bound) return Sign::Positive;
    if (det < -bound) return Sign::Negative;
    return Sign::Uncertain;
}

// The ray passes inside iff the three edge orientations det[v_i - o, v_j - o, d]
// agree in sign (Plücker-style side tests, as in the watertight literature),
// and the plane lies ahead: det[v1-v0, v2-v0, v0-o] has the sign of -det[..., d].
Crossing rayCrossesTriangle(dvec3 o, dvec3 d, dvec3 v0, dvec3 v1, dvec3 v2) {
    dvec3 a = v0 - o, b = v1 - o, c = v2 - o;
    Sign s[3] = {orientation(a, b, d), orientation(b, c, d), orientation(c, a, d)};
    bool anyPos = false, anyNeg = false, anyUncertain = false;
    for (Sign x : s) {
        anyPos |= x == Sign::Positive;
        anyNeg |= x == Sign::Negative;
        anyUncertain |= x == Sign::Uncertain;
    }
    if (anyPos && anyNeg) return Crossing::Outside;
    dvec3 n = glm::cross(v1 - v0, v2 - v0);
    double facing = glm::dot(n, d);
    double distance = glm::dot(n, a);  // n·(v0 - o): same sign as facing when the plane is ahead
    if (facing == 0.0 || !(distance * facing > 0.0)) return Crossing::Outside;
    return anyUncertain ? Crossing::OnBoundary : Crossing::Inside;
}

}  // namespace rt::stability
