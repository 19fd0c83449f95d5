#include "surface.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace embree_ref {
namespace {

float maxComponent(vec3 v) { return std::max(std::max(v.x, v.y), v.z); }

// γ(n) = n·u / (1 - n·u), u = 2^-24 (Higham §3.1).
float gammaBound(int n) {
    const float u = 5.9604644775390625e-8f;
    return float(n) * u / (1.0f - float(n) * u);
}

vec3 refineSphereHit(vec3 p, vec3 center, float radius) {
    vec3 d = p - center;
    float len = glm::length(d);
    return len > 0.0f ? center + d * (radius / len) : p;
}

vec3 refineCylinderHit(vec3 p, vec3 base, vec3 top, float radius, CylinderPart part) {
    vec3 ba = top - base;
    float baba = glm::dot(ba, ba);
    if (part == CylinderPart::BaseCap) return p - ba * (glm::dot(p - base, ba) / baba);
    if (part == CylinderPart::TopCap) return p - ba * (glm::dot(p - top, ba) / baba);
    vec3 rel = p - base;
    vec3 axial = ba * (glm::dot(rel, ba) / baba);
    vec3 radial = rel - axial;
    float len = glm::length(radial);
    return len > 0.0f ? base + axial + radial * (radius / len) : p;
}

// Inside the wall: the ray starts within the infinite cylinder, or enters it
// beyond the segment (through an open end); a cap: the ray leaves the slab through it.
bool cylinderHitFromInside(const Ray& ray, vec3 base, vec3 top, float radius, CylinderPart part) {
    vec3 ba = top - base;
    float bard = glm::dot(ba, ray.dir);
    if (part == CylinderPart::BaseCap) return bard < 0.0f;
    if (part == CylinderPart::TopCap) return bard > 0.0f;
    vec3 oc = ray.origin - base;
    vec3 bxo = glm::cross(ba, oc);
    float baba = glm::dot(ba, ba);
    float k0 = glm::dot(bxo, bxo) - radius * radius * baba;
    if (k0 < 0.0f) return true;
    vec3 bxd = glm::cross(ba, ray.dir);
    float k2 = glm::dot(bxd, bxd);
    float k1 = glm::dot(bxo, bxd);
    float tEntry = (-k1 - std::sqrt(std::max(0.0f, k1 * k1 - k2 * k0))) / k2;
    float yEntry = glm::dot(ba, oc) + tEntry * bard;
    return !(yEntry >= 0.0f && yEntry <= baba);
}

vec3 cylinderNormal(vec3 p, vec3 base, vec3 top, CylinderPart part) {
    vec3 ba = top - base;
    if (part == CylinderPart::BaseCap) return -ba;
    if (part == CylinderPart::TopCap) return ba;
    vec3 rel = p - base;
    return rel - ba * (glm::dot(rel, ba) / glm::dot(ba, ba));
}

float nextUp(float x) { return std::nextafter(x, INFINITY); }
float nextDown(float x) { return std::nextafter(x, -INFINITY); }

// pbrt-v4 §6.8.6: step past the error box along the normal, then one more ulp away from p.
vec3 offsetRayErrorBounds(vec3 p, vec3 pError, vec3 n) {
    vec3 offset = glm::dot(glm::abs(n), pError) * n;
    vec3 po = p + offset;
    for (int i = 0; i < 3; ++i)
        po[i] = offset[i] > 0.0f ? nextUp(po[i]) : offset[i] < 0.0f ? nextDown(po[i]) : po[i];
    return po;
}

vec3 mirrorDirection(vec3 d, vec3 n) { return d - 2.0f * glm::dot(d, n) * n; }

// The mirror direction about ns, else about n, else d itself: never under the surface.
vec3 reflectedDirection(vec3 d, vec3 n, vec3 ns) {
    vec3 r = mirrorDirection(d, ns);
    if (glm::dot(r, n) > 0.0f) return r;
    r = mirrorDirection(d, n);
    if (glm::dot(r, n) > 0.0f) return r;
    return d;
}

// Snell's law in vector form (Heckbert & Hanrahan); false on total internal reflection.
bool snellDirection(vec3 u, vec3 m, float eta, vec3& t) {
    float cosI = -glm::dot(u, m);
    float k = 1.0f - eta * eta * (1.0f - cosI * cosI);
    t = vec3(0.0f);
    if (k < 0.0f) return false;
    t = glm::normalize(eta * u + (eta * cosI - std::sqrt(k)) * m);
    return true;
}

}  // namespace

SurfaceSample sphereSurface(const Ray& ray, float t, vec3 center, float radius) {
    SurfaceSample s;
    s.p = refineSphereHit(ray.origin + t * ray.dir, center, radius);
    s.n = (s.p - center) / radius;
    vec3 f = ray.origin - center;
    s.outside = !(glm::dot(f, f) < radius * radius);
    if (!s.outside) s.n = -s.n;
    s.pError = gammaBound(7) * (glm::abs(center) + vec3(radius));
    return s;
}

SurfaceSample triangleSurface(const Ray& ray, vec3 v0, vec3 v1, vec3 v2, vec2 bary) {
    SurfaceSample s;
    float b0 = 1.0f - bary.x - bary.y;
    s.p = v0 * b0 + v1 * bary.x + v2 * bary.y;
    s.n = glm::cross(v1 - v0, v2 - v0);
    s.outside = !(glm::dot(s.n, ray.dir) > 0.0f);
    if (!s.outside) s.n = -s.n;
    vec3 extent = glm::max(glm::max(glm::abs(v1 - v0), glm::abs(v2 - v0)), glm::abs(v2 - v1));
    s.pError = gammaBound(7) * (glm::abs(b0 * v0) + glm::abs(bary.x * v1) + glm::abs(bary.y * v2)) +
               vec3(gammaBound(16) * maxComponent(extent));
    return s;
}

SurfaceSample cylinderSurface(const Ray& ray, float t, vec3 base, vec3 top, float radius, CylinderPart part) {
    SurfaceSample s;
    s.p = refineCylinderHit(ray.origin + t * ray.dir, base, top, radius, part);
    s.n = cylinderNormal(s.p, base, top, part);
    s.outside = !cylinderHitFromInside(ray, base, top, radius, part);
    if (!s.outside) s.n = -s.n;
    s.pError = gammaBound(9) * (glm::abs(base) + glm::abs(top - base) + vec3(radius) + glm::abs(s.p));
    return s;
}

vec3 feelerOrigin(const SurfaceSample& s, vec3 n) { return offsetRayErrorBounds(s.p, s.pError, n); }

Ray reflectedRay(const Ray& incoming, const SurfaceSample& s, vec3 n, vec3 ns) {
    Ray r;
    r.dir = reflectedDirection(incoming.dir, n, ns);
    r.origin = offsetRayErrorBounds(s.p, s.pError, n);
    return r;
}

// Entering: eta = 1/ior, leaving: eta = ior. A shading normal that bends the
// direction back to the incoming side yields to the geometric normal; total
// internal reflection gives the mirror child instead.
Ray refractedRay(const Ray& incoming, const SurfaceSample& s, vec3 n, vec3 ns, float ior) {
    float eta = s.outside ? 1.0f / ior : ior;
    vec3 u = glm::normalize(incoming.dir);
    vec3 t;
    bool transmitted = snellDirection(u, ns, eta, t);
    if (transmitted && !(glm::dot(t, n) < 0.0f)) transmitted = snellDirection(u, n, eta, t);
    if (!transmitted || !(glm::dot(t, n) < 0.0f)) return reflectedRay(incoming, s, n, ns);
    return {offsetRayErrorBounds(s.p, s.pError, -n), t};
}

// Phong 1975 with the Blinn half vector; lights behind the surface add nothing.
vec3 phongDirectTerm(vec3 n, vec3 l, vec3 v, vec3 kd, vec3 ks, float shininess, vec3 intensity) {
    float nDotL = glm::dot(n, l);
    if (!(nDotL > 0.0f)) return vec3(0.0f);
    vec3 h = glm::normalize(v + l);
    float nDotH = std::max(0.0f, glm::dot(n, h));
    float highlight = shininess > 0.0f ? std::pow(nDotH, shininess) : 1.0f;
    return intensity * (kd * nDotL + ks * highlight);
}

}  // namespace embree_ref
