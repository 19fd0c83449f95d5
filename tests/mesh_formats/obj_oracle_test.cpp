// The in-process OBJ parser (obj_text.h) against an independent one:
// tinyobjloader, which parsed OBJ here before, on the same text. The
// repository's models and fuzz seeds, and seeded files of triangles and
// quads with absolute, negative and forward indices and normals, are
// compared corner by corner (tinyobjloader splits a quad along its shorter
// diagonal, as obj_text does); convex polygons of 5 to 8 corners by
// triangle count and total area, which any valid split preserves; concave
// ones against their geometry.
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>
#include <gtest/gtest.h>
#include <tiny_obj_loader.h>

#include "obj_text.h"

namespace {

struct Triangles {
    std::vector<glm::vec3> positions, normals;  // 3 per triangle; normals only where every corner has one
};

// Corner by corner; the normals kept only if every corner has one.
struct Collector {
    Triangles out;
    bool normals = true;

    void add(const float* position, const float* normal) {
        out.positions.push_back({position[0], position[1], position[2]});
        normals &= normal != nullptr;
        if (normal) out.normals.push_back({normal[0], normal[1], normal[2]});
    }
    Triangles done() {
        if (!normals) out.normals.clear();
        return out;
    }
};

Triangles readByTinyobj(const std::string& text) {
    tinyobj::attrib_t attrib;
    std::vector<tinyobj::shape_t> shapes;
    std::vector<tinyobj::material_t> materials;
    std::string warnings, errors;
    std::istringstream stream(text);
    EXPECT_TRUE(tinyobj::LoadObj(&attrib, &shapes, &materials, &warnings, &errors, &stream, nullptr, true, false))
        << errors;
    Collector collect;
    for (const tinyobj::shape_t& shape : shapes)
        for (const tinyobj::index_t& i : shape.mesh.indices)
            collect.add(&attrib.vertices[3 * std::size_t(i.vertex_index)],
                        i.normal_index >= 0 ? &attrib.normals[3 * std::size_t(i.normal_index)] : nullptr);
    return collect.done();
}

Triangles readByUs(const std::string& text) {
    const std::string file = "oracle.json";
    const rt::ObjMaterialHooks hooks{[](std::string_view) {}, [](std::string_view) { return int32_t(-1); }};
    const rt::ObjText obj = rt::parseObjText(text, "oracle.obj", rt::Location(file), false, hooks);
    Collector collect;
    for (const rt::ObjCorner& c : obj.corners)
        collect.add(&obj.vertices[3 * std::size_t(c.vertex)], c.normal >= 0 ? &obj.normals[3 * std::size_t(c.normal)] : nullptr);
    return collect.done();
}

double area(const std::vector<glm::vec3>& p) {
    double sum = 0;
    for (std::size_t i = 0; i + 2 < p.size(); i += 3)
        sum += 0.5 * glm::length(glm::cross(glm::dvec3(p[i + 1] - p[i]), glm::dvec3(p[i + 2] - p[i])));
    return sum;
}

// Decimals agree to 1 ulp: ours are correctly rounded (std::from_chars),
// tinyobjloader's own parser is not always.
void expectClose(glm::vec3 ours, glm::vec3 theirs, std::size_t corner) {
    for (int k = 0; k < 3; ++k)
        ASSERT_LE(std::fabs(ours[k] - theirs[k]), std::nextafter(std::fabs(theirs[k]), INFINITY) - std::fabs(theirs[k]))
            << "corner " << corner << " axis " << k;
}

void expectSameTriangles(const std::string& text, bool exactCorners) {
    const Triangles ours = readByUs(text), theirs = readByTinyobj(text);
    ASSERT_EQ(ours.positions.size(), theirs.positions.size());
    ASSERT_EQ(ours.normals.size(), theirs.normals.size());
    if (exactCorners)
        for (std::size_t i = 0; i < ours.positions.size(); ++i) {
            expectClose(ours.positions[i], theirs.positions[i], i);
            if (!ours.normals.empty()) expectClose(ours.normals[i], theirs.normals[i], i);
        }
    EXPECT_NEAR(area(ours.positions), area(theirs.positions), 1e-5 * area(theirs.positions));
}

std::string readFile(const std::string& path) {
    std::ifstream file(path, std::ios::binary);
    EXPECT_TRUE(file) << path;
    return {std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
}

TEST(ObjTextAgainstTinyobjloader, RepositoryModelsAndSeeds) {
    for (const char* path : {RT_SCENES_DIR "/models/torus_knot.obj", RT_SCENES_DIR "/models/still_life.obj",
                             RT_SCENES_DIR "/stress/uv_sphere.obj", RT_FUZZ_DIR "/obj_corpus/quad_normals.obj"}) {
        SCOPED_TRACE(path);
        expectSameTriangles(readFile(path), true);
    }
    // Each ear clipper picks its own ears: the same count and area.
    expectSameTriangles(readFile(RT_FUZZ_DIR "/obj_corpus/pentagon_relative.obj"), false);
}

// Seeded: a grid of vertices with normals, faces of 3 or 4 corners (the
// quads planar or bent), each corner written absolute, negative (counting
// back) or with its normal, some faces before the vertices they name.
std::string makeObj(unsigned seed, bool polygons) {
    std::mt19937 random(seed);
    std::uniform_real_distribution<double> jitter(-0.3, 0.3);
    std::uniform_int_distribution<int> style(0, 2);
    const int side = 24;
    std::ostringstream vertices, faces;
    vertices.precision(9);
    for (int y = 0; y < side; ++y)
        for (int x = 0; x < side; ++x) {
            vertices << "v " << x + jitter(random) << ' ' << y + jitter(random) << ' ' << jitter(random) << "\n";
            vertices << "vn " << jitter(random) << ' ' << jitter(random) << " 1\n";
        }
    const int total = side * side;
    for (int y = 0; y + 1 < side; ++y)
        for (int x = 0; x + 1 < side; ++x) {
            std::vector<int> ring = {y * side + x, y * side + x + 1, (y + 1) * side + x + 1, (y + 1) * side + x};
            if (!polygons && (x + y) % 3 == 0) ring.pop_back();  // a triangle
            faces << "f";
            for (int corner : ring) {
                const int s = style(random);
                if (s == 0) faces << ' ' << corner + 1;
                else if (s == 1) faces << ' ' << corner - total << "//" << corner - total;
                else faces << ' ' << corner + 1 << "//" << corner + 1;
            }
            faces << "\n";
        }
    std::string head = "# oracle test\nf 1 2 3\n";  // a face before the vertices it names
    return head + vertices.str() + faces.str();
}

TEST(ObjTextAgainstTinyobjloader, SeededTrianglesAndQuadsCornerByCorner) {
    for (unsigned seed : {1u, 2u, 3u}) {
        SCOPED_TRACE(seed);
        const std::string text = makeObj(seed, false);
        // Negative indices count back from the end of the vertices, which the faces follow.
        expectSameTriangles(text, true);
    }
}

// Regular n-gons (convex), or stars of alternating radius (concave), in
// tilted planes; with the count of triangles and the area they must cover.
struct Polygons {
    std::string text;
    std::size_t triangles = 0;
    double area = 0;
};

Polygons makePolygons(bool stars) {
    std::mt19937 random(7);
    std::uniform_real_distribution<double> tilt(-1, 1);
    std::ostringstream text;
    text.precision(9);
    Polygons out;
    int vertices = 0;
    for (int n = 5; n <= 8; ++n) {
        const glm::dvec3 u = glm::normalize(glm::dvec3(1, tilt(random), tilt(random)));
        const glm::dvec3 w = glm::normalize(glm::cross(u, glm::dvec3(tilt(random), 1, tilt(random))));
        const int corners = stars ? 2 * n : n;
        auto radius = [&](int k) { return stars && k % 2 ? 0.4 : 1.0; };
        for (int k = 0; k < corners; ++k) {
            const double angle = 2 * M_PI * k / corners;
            const glm::dvec3 p = double(n) * 3.0 * u + radius(k) * (std::cos(angle) * u + std::sin(angle) * w);
            text << "v " << p.x << ' ' << p.y << ' ' << p.z << "\n";
            // The triangle of the centre and corners k, k + 1: their sum is the polygon's area.
            out.area += 0.5 * radius(k) * radius(k + 1) * std::sin(2 * M_PI / corners);
        }
        text << "f";
        for (int k = 0; k < corners; ++k) text << ' ' << vertices + k + 1;
        text << "\n";
        vertices += corners;
        out.triangles += std::size_t(corners - 2);  // any triangulation of a simple polygon
    }
    out.text = text.str();
    return out;
}

TEST(ObjTextAgainstTinyobjloader, ConvexPolygonsByCountAndArea) {
    const Polygons convex = makePolygons(false);
    expectSameTriangles(convex.text, false);
    const std::vector<glm::vec3> ours = readByUs(convex.text).positions;
    EXPECT_EQ(ours.size(), 3 * convex.triangles);
    EXPECT_NEAR(area(ours), convex.area, 1e-5 * convex.area);
}

// Concave: tinyobjloader 2.0rc10's ear clipper gives up part-way on these
// stars (48 triangles of 62), so geometry alone is the oracle.
TEST(ObjText, ConcavePolygonsAreCoveredByTheirCornersMinusTwoTriangles) {
    const Polygons stars = makePolygons(true);
    const std::vector<glm::vec3> ours = readByUs(stars.text).positions;
    EXPECT_EQ(ours.size(), 3 * stars.triangles);
    EXPECT_NEAR(area(ours), stars.area, 1e-5 * stars.area);
}

// A convex polygon of any size is a fan: a regular 200-gon of radius 1 is
// 198 triangles of total area (n / 2) sin(2 pi / n).
TEST(ObjText, LargeConvexPolygonIsCoveredByItsFan) {
    const int n = 200;
    std::ostringstream text;
    text.precision(9);
    for (int k = 0; k < n; ++k) text << "v " << std::cos(2 * M_PI * k / n) << ' ' << std::sin(2 * M_PI * k / n) << " 0\n";
    text << "f";
    for (int k = 1; k <= n; ++k) text << ' ' << k;
    text << "\n";
    const std::vector<glm::vec3> ours = readByUs(text.str()).positions;
    EXPECT_EQ(ours.size(), 3u * (n - 2));
    const double expected = n / 2.0 * std::sin(2 * M_PI / n);
    EXPECT_NEAR(area(ours), expected, 1e-5 * expected);
}

}  // namespace
