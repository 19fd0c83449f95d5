// Tessellated test meshes with float32 vertices shared by index, so that two
// triangles meeting at an edge see bit-identical endpoints (the premise of a
// watertight test), plus the adjacency the crack sweep aims rays at.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

namespace rt::stability {

struct Mesh {
    std::vector<glm::vec3> vertices;
    std::vector<std::array<uint32_t, 3>> triangles;
    bool closed = false;        // every edge has exactly two triangles
    glm::dvec3 interior{0.0};   // a point well inside (closed meshes only)
    double interiorRadius = 0;  // ball around `interior` that stays inside
};

// A UV sphere of `rings` latitude bands × `segments` longitude cells, every
// quad split into two triangles, the poles as triangle fans; radius `scale`,
// centred at `center` (vertices rounded to float once, then shared).
Mesh uvSphere(glm::dvec3 center, double scale, int segments, int rings);

// An n × n grid on a gentle height field, interior vertices jittered by up to
// 0.3 of a cell (seeded), side `scale`, lower corner at `corner`. Open.
Mesh jitteredGrid(glm::dvec3 corner, double scale, int n, uint32_t seed);

struct MeshAdjacency {
    std::vector<std::array<uint32_t, 2>> interiorEdges;    // vertex pairs with two triangles
    std::vector<uint32_t> interiorVertices;                // vertices not on an open boundary
    std::vector<std::vector<uint32_t>> trianglesAtVertex;  // the one-ring
};

MeshAdjacency buildAdjacency(const Mesh& mesh);

// Shortest edge, to tell whether the mesh survived rounding to float.
double shortestEdge(const Mesh& mesh);

}  // namespace rt::stability
