// The host oracle's sign tests. Inputs are float32 values (exact in double);
// each predicate is evaluated in double together with a forward error bound,
// and answers "uncertain" when the bound does not separate the result from 0
// (a static filter in the sense of Shewchuk, "Adaptive Precision
// Floating-Point Arithmetic and Fast Robust Geometric Predicates", DCG 1997).
// The uncertain band is ~1e-15 relative, eight orders of magnitude below
// float32 rounding, so it only ever holds rays that graze an edge exactly.
#pragma once

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

namespace rt::stability {

using dvec3 = glm::dvec3;

enum class Sign { Negative, Uncertain, Positive };

// Sign of det[a, b, c] = (a × b)·c.
Sign orientation(dvec3 a, dvec3 b, dvec3 c);

enum class Crossing { Outside, OnBoundary, Inside };

// Where the line o + t d, t > 0, meets triangle (v0, v1, v2): strictly inside,
// on an edge or vertex within the error bound, or outside (or behind o, or
// parallel to the plane).
Crossing rayCrossesTriangle(dvec3 o, dvec3 d, dvec3 v0, dvec3 v1, dvec3 v2);

}  // namespace rt::stability
