// The in-process PLY reader (ply_reader.h) against an independent one:
// assimp 5.2's, which read PLY here before, on the same bytes. Files of
// many layouts are written from the PLY specification with a seeded
// generator (both byte orders and ASCII, integer and double coordinates,
// normals, skipped properties and elements, polygons), plus the repository's
// own geodesic sphere. Triangles are compared corner by corner where every
// face is a triangle (no choice of split), and by count and total area where
// faces are convex planar polygons (any split of one has the same area).
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "ply_reader.h"

namespace {

struct Triangles {
    std::vector<glm::vec3> positions, normals;  // 3 per triangle
};

Triangles readByAssimp(const std::string& bytes) {
    Assimp::Importer importer;
    const aiScene* scene = importer.ReadFileFromMemory(bytes.data(), bytes.size(), aiProcess_Triangulate, "ply");
    EXPECT_NE(scene, nullptr) << importer.GetErrorString();
    Triangles out;
    if (scene == nullptr) return out;
    for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
        const aiMesh& mesh = *scene->mMeshes[m];
        for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
            if (mesh.mFaces[f].mNumIndices != 3) continue;
            for (unsigned k = 0; k < 3; ++k) {
                const unsigned v = mesh.mFaces[f].mIndices[k];
                out.positions.push_back({mesh.mVertices[v].x, mesh.mVertices[v].y, mesh.mVertices[v].z});
                if (mesh.HasNormals()) out.normals.push_back({mesh.mNormals[v].x, mesh.mNormals[v].y, mesh.mNormals[v].z});
            }
        }
    }
    return out;
}

Triangles readByUs(const std::string& bytes) {
    const std::string file = "oracle.json", name = "oracle.ply";
    const rt::MeshReadResult read = rt::readPly(bytes, name, rt::Location(file));
    if (read.corners.empty()) return {read.positions, read.normals};
    Triangles out;  // the indexed mesh, 3 vertices per triangle as assimp's is laid out above
    for (uint32_t v : read.corners) {
        out.positions.push_back(read.positions.at(v));
        if (!read.normals.empty()) out.normals.push_back(read.normals.at(v));
    }
    return out;
}

double area(const std::vector<glm::vec3>& p) {
    double sum = 0;
    for (std::size_t i = 0; i + 2 < p.size(); i += 3) sum += 0.5 * glm::length(glm::cross(p[i + 1] - p[i], p[i + 2] - p[i]));
    return sum;
}

struct Layout {
    const char* format;    // ascii, binary_little_endian, binary_big_endian
    bool doubles = false;  // coordinates as double
    bool normals = false;
    bool extras = false;  // a uchar colour per vertex, an int per face, an "edge" element
    bool polygons = false;  // faces of 3 to 6 corners (convex, planar)
    const char* indexType = "int";
};

void put(std::string& out, const Layout& layout, double value, int bytes, bool isFloat) {
    if (std::strcmp(layout.format, "ascii") == 0) {
        std::ostringstream text;
        text.precision(9);
        text << value << ' ';
        out += text.str();
        return;
    }
    unsigned char raw[8];
    if (isFloat && bytes == 4) { const float f = float(value); std::memcpy(raw, &f, 4); }
    else if (isFloat) std::memcpy(raw, &value, 8);
    else if (bytes == 1) raw[0] = uint8_t(value);
    else { const auto i = uint32_t(int64_t(value)); std::memcpy(raw, &i, 4); }
    if (std::strcmp(layout.format, "binary_big_endian") == 0)
        for (int i = 0; i < bytes / 2; ++i) std::swap(raw[i], raw[bytes - 1 - i]);
    out.append(reinterpret_cast<const char*>(raw), std::size_t(bytes));
}

void endRow(std::string& out, const Layout& layout) {
    if (std::strcmp(layout.format, "ascii") == 0) out += '\n';
}

// A seeded soup: each face its own ring of vertices on a random plane.
std::string makePly(const Layout& layout, unsigned seed, int faces) {
    std::mt19937 random(seed);
    std::uniform_real_distribution<double> coordinate(-10, 10);
    std::uniform_int_distribution<int> corners(3, layout.polygons ? 6 : 3);
    std::vector<std::vector<glm::dvec3>> rings;
    std::size_t vertices = 0;
    for (int f = 0; f < faces; ++f) {
        const glm::dvec3 centre{coordinate(random), coordinate(random), coordinate(random)};
        const glm::dvec3 u = glm::normalize(glm::dvec3{coordinate(random), coordinate(random), coordinate(random)});
        const glm::dvec3 w = glm::normalize(glm::cross(u, glm::dvec3{0.3, 0.9, 0.1}));
        std::vector<glm::dvec3> ring;
        const int n = corners(random);
        for (int k = 0; k < n; ++k) {  // a regular polygon: convex and planar
            const double angle = 2 * M_PI * k / n;
            ring.push_back(centre + std::cos(angle) * u + std::sin(angle) * w);
        }
        vertices += ring.size();
        rings.push_back(ring);
    }
    const char* real = layout.doubles ? "double" : "float";
    std::string out = std::string("ply\nformat ") + layout.format + " 1.0\ncomment oracle test\n";
    out += "element vertex " + std::to_string(vertices) + "\n";
    for (const char* axis : {"x", "y", "z"}) out += std::string("property ") + real + " " + axis + "\n";
    if (layout.extras) out += "property uchar red\n";
    if (layout.normals)
        for (const char* axis : {"nx", "ny", "nz"}) out += std::string("property float ") + axis + "\n";
    out += "element face " + std::to_string(faces) + "\nproperty list uchar " + layout.indexType + " vertex_indices\n";
    if (layout.extras) out += "property int flags\nelement edge 2\nproperty int vertex1\nproperty int vertex2\n";
    out += "end_header\n";
    const int realBytes = layout.doubles ? 8 : 4;
    for (const auto& ring : rings)
        for (const glm::dvec3& v : ring) {
            for (int k = 0; k < 3; ++k) put(out, layout, v[k], realBytes, true);
            if (layout.extras) put(out, layout, 200, 1, false);
            if (layout.normals) {
                const glm::dvec3 n = glm::normalize(v);
                for (int k = 0; k < 3; ++k) put(out, layout, n[k], 4, true);
            }
            endRow(out, layout);
        }
    const int indexBytes = std::strcmp(layout.indexType, "uchar") == 0 ? 1 : 4;
    std::size_t first = 0;
    for (const auto& ring : rings) {
        put(out, layout, double(ring.size()), 1, false);
        for (std::size_t k = 0; k < ring.size(); ++k) put(out, layout, double(first + k), indexBytes, false);
        if (layout.extras) put(out, layout, 7, 4, false);
        endRow(out, layout);
        first += ring.size();
    }
    if (layout.extras)
        for (int e = 0; e < 2; ++e) {
            put(out, layout, 0, 4, false);
            put(out, layout, 1, 4, false);
            endRow(out, layout);
        }
    return out;
}

// Binary values are the same bits. ASCII decimals agree to 1 ulp: ours are
// correctly rounded (std::from_chars), assimp's fast_atof is not always.
void expectClose(glm::vec3 ours, glm::vec3 theirs, bool ascii, std::size_t corner) {
    for (int k = 0; k < 3; ++k) {
        if (ascii) ASSERT_LE(std::fabs(ours[k] - theirs[k]), std::nextafter(std::fabs(theirs[k]), INFINITY) - std::fabs(theirs[k])) << "corner " << corner;
        else ASSERT_EQ(ours[k], theirs[k]) << "corner " << corner;
    }
}

void expectSameTriangles(const std::string& bytes, bool exactCorners) {
    const Triangles ours = readByUs(bytes), theirs = readByAssimp(bytes);
    ASSERT_EQ(ours.positions.size(), theirs.positions.size());
    ASSERT_EQ(ours.normals.size(), theirs.normals.size());
    const bool ascii = bytes.find("format ascii") != std::string::npos;
    if (exactCorners) {
        for (std::size_t i = 0; i < ours.positions.size(); ++i) {
            expectClose(ours.positions[i], theirs.positions[i], ascii, i);
            if (!ours.normals.empty()) expectClose(ours.normals[i], theirs.normals[i], ascii, i);
        }
    }
    // Float rounding of the corners only: the sums agree to 1e-6 relative.
    EXPECT_NEAR(area(ours.positions), area(theirs.positions), 1e-6 * area(theirs.positions));
}

TEST(PlyReaderAgainstAssimp, TrianglesOfEveryLayoutCornerByCorner) {
    unsigned seed = 1;
    for (const char* format : {"ascii", "binary_little_endian", "binary_big_endian"})
        for (bool doubles : {false, true})
            for (bool normals : {false, true})
                for (bool extras : {false, true}) {
                    SCOPED_TRACE(std::string(format) + (doubles ? " double" : " float") + (normals ? " normals" : "") +
                                 (extras ? " extras" : ""));
                    expectSameTriangles(makePly({format, doubles, normals, extras, false, "int"}, seed++, 200), true);
                }
}

TEST(PlyReaderAgainstAssimp, ConvexPolygonsByCountAndArea) {
    for (const char* format : {"ascii", "binary_little_endian", "binary_big_endian"}) {
        SCOPED_TRACE(format);
        expectSameTriangles(makePly({format, false, true, false, true, "uint"}, 99, 300), false);
    }
}

TEST(PlyReaderAgainstAssimp, RepositoryGeodesicSphere) {
    std::ifstream file(RT_SCENES_DIR "/models/geodesic_sphere.ply", std::ios::binary);
    ASSERT_TRUE(file);
    const std::string bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
    expectSameTriangles(bytes, true);
}

}  // namespace
