#include "closed_meshes.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <random>
#include <set>

#include <glm/geometric.hpp>

namespace rt::stability {

Mesh uvSphere(glm::dvec3 center, double scale, int segments, int rings) {
    Mesh m;
    m.closed = true;
    m.interior = center;
    m.interiorRadius = 0.5 * scale;
    auto add = [&](glm::dvec3 unit) { m.vertices.push_back(glm::vec3(center + scale * unit)); };
    add({0, 0, 1});
    for (int r = 1; r < rings; ++r) {
        double theta = std::numbers::pi * r / rings;
        for (int s = 0; s < segments; ++s) {
            double phi = 2.0 * std::numbers::pi * s / segments;
            add({std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)});
        }
    }
    add({0, 0, -1});
    auto ringVertex = [&](int r, int s) { return uint32_t(1 + (r - 1) * segments + (s % segments)); };
    uint32_t south = uint32_t(m.vertices.size() - 1);
    for (int s = 0; s < segments; ++s) m.triangles.push_back({0, ringVertex(1, s), ringVertex(1, s + 1)});
    for (int r = 1; r < rings - 1; ++r)
        for (int s = 0; s < segments; ++s) {
            uint32_t a = ringVertex(r, s), b = ringVertex(r, s + 1), c = ringVertex(r + 1, s), d = ringVertex(r + 1, s + 1);
            m.triangles.push_back({a, c, d});
            m.triangles.push_back({a, d, b});
        }
    for (int s = 0; s < segments; ++s) m.triangles.push_back({south, ringVertex(rings - 1, s + 1), ringVertex(rings - 1, s)});
    return m;
}

Mesh jitteredGrid(glm::dvec3 corner, double scale, int n, uint32_t seed) {
    Mesh m;
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> jitter(-0.3, 0.3);
    double cell = 1.0 / n;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            double u = i * cell, v = j * cell;
            bool interior = i > 0 && j > 0 && i < n && j < n;
            if (interior) {
                u += jitter(rng) * cell;
                v += jitter(rng) * cell;
            }
            double h = 0.05 * std::sin(6.0 * u) * std::cos(5.0 * v);
            m.vertices.push_back(glm::vec3(corner + scale * glm::dvec3(u, v, h)));
        }
    auto at = [&](int i, int j) { return uint32_t(j * (n + 1) + i); };
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            m.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
            m.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
        }
    return m;
}

MeshAdjacency buildAdjacency(const Mesh& mesh) {
    MeshAdjacency adj;
    adj.trianglesAtVertex.resize(mesh.vertices.size());
    std::map<std::pair<uint32_t, uint32_t>, int> edgeUse;
    for (uint32_t t = 0; t < mesh.triangles.size(); ++t)
        for (int k = 0; k < 3; ++k) {
            uint32_t a = mesh.triangles[t][k], b = mesh.triangles[t][(k + 1) % 3];
            adj.trianglesAtVertex[a].push_back(t);
            ++edgeUse[{std::min(a, b), std::max(a, b)}];
        }
    std::set<uint32_t> boundary;
    for (const auto& [edge, uses] : edgeUse) {
        if (uses == 2) adj.interiorEdges.push_back({edge.first, edge.second});
        else {
            boundary.insert(edge.first);
            boundary.insert(edge.second);
        }
    }
    for (uint32_t v = 0; v < mesh.vertices.size(); ++v)
        if (!boundary.count(v)) adj.interiorVertices.push_back(v);
    return adj;
}

double shortestEdge(const Mesh& mesh) {
    double shortest = std::numeric_limits<double>::max();
    for (const auto& tri : mesh.triangles)
        for (int k = 0; k < 3; ++k)
            shortest = std::min(shortest, glm::length(glm::dvec3(mesh.vertices[tri[k]]) -
                                                      glm::dvec3(mesh.vertices[tri[(k + 1) % 3]])));
    return shortest;
}

}  // namespace rt::stability
