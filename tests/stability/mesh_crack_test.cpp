// Case 1: rays aimed at shared edges and shared vertices of tessellated meshes.
// A crack is a ray the oracle sees crossing the surface (inside a candidate
// triangle or on a shared boundary) that hits none of the triangles around the
// aim point; an escape is the same for rays cast from inside the closed mesh
// (Embree's verify suite tolerates at most 0.002 % escapes; the bar here is 0);
// a double hit is a ray strictly inside exactly one triangle that the method
// reports on two or more.
#include <cmath>
#include <random>
#include <set>

#include <gtest/gtest.h>

#include "closed_meshes.h"
#include "exact_predicates.h"
#include "gpu_test_env.h"
#include "stability_csv.h"
#include "sweep_format.h"
#include "sweep_size.h"

namespace rt::stability {
namespace {

struct MethodName {
    uint32_t value;
    const char* name;
};
const MethodName kTriangleMethods[] = {
    {RT_TRIANGLE_CRAMER, "cramer"}, {RT_TRIANGLE_MOLLER_TRUMBORE, "moller-trumbore"}, {RT_TRIANGLE_WATERTIGHT, "watertight"}};

struct AimedRay {
    glm::vec3 origin, dir;
    std::vector<uint32_t> candidates;  // the triangles around the aim point
    bool shouldHit = false;            // oracle: inside or on the boundary of a candidate
    bool uniqueInside = false;         // oracle: strictly inside exactly one, on no boundary
};

struct Tally {
    size_t rays = 0, failures = 0, doubles = 0, excluded = 0;
};

std::vector<uint32_t> unionOfRings(const MeshAdjacency& adj, std::initializer_list<uint32_t> vertices) {
    std::set<uint32_t> all;
    for (uint32_t v : vertices) all.insert(adj.trianglesAtVertex[v].begin(), adj.trianglesAtVertex[v].end());
    return {all.begin(), all.end()};
}

void classify(const Mesh& mesh, AimedRay& ray) {
    int inside = 0, boundary = 0;
    for (uint32_t t : ray.candidates) {
        const auto& tri = mesh.triangles[t];
        Crossing c = rayCrossesTriangle(dvec3(ray.origin), dvec3(ray.dir), dvec3(mesh.vertices[tri[0]]),
                                        dvec3(mesh.vertices[tri[1]]), dvec3(mesh.vertices[tri[2]]));
        inside += c == Crossing::Inside;
        boundary += c == Crossing::OnBoundary;
    }
    ray.shouldHit = inside + boundary > 0;
    ray.uniqueInside = inside == 1 && boundary == 0;
}

// Rays aimed at random points of interior edges and at interior vertices, from
// outside (above the local surface) or from a random point inside the mesh.
std::vector<AimedRay> aimRays(const Mesh& mesh, const MeshAdjacency& adj, double scale, bool fromInside,
                              size_t count, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> uni(0.0, 1.0);
    std::normal_distribution<double> gauss;
    auto randomUnit = [&] { return glm::normalize(dvec3(gauss(rng), gauss(rng), gauss(rng))); };
    std::vector<AimedRay> rays;
    for (size_t i = 0; i < count; ++i) {
        AimedRay r;
        dvec3 target;
        if (i % 3 != 2) {  // two thirds edges, one third vertices
            const auto& e = adj.interiorEdges[rng() % adj.interiorEdges.size()];
            double u = 0.05 + 0.9 * uni(rng);
            target = dvec3(glm::vec3((1 - u) * dvec3(mesh.vertices[e[0]]) + u * dvec3(mesh.vertices[e[1]])));
            r.candidates = unionOfRings(adj, {e[0], e[1]});
        } else {
            uint32_t v = adj.interiorVertices[rng() % adj.interiorVertices.size()];
            target = dvec3(mesh.vertices[v]);
            r.candidates = unionOfRings(adj, {v});
        }
        dvec3 origin;
        if (fromInside) {
            origin = mesh.interior + mesh.interiorRadius * std::cbrt(uni(rng)) * randomUnit();
        } else {
            dvec3 up = mesh.closed ? glm::normalize(target - mesh.interior) : dvec3(0, 0, 1);
            dvec3 away = glm::normalize(up + 0.7 * randomUnit());
            if (glm::dot(away, up) < 0.2) away = up;
            origin = target + 1.5 * scale * away;
        }
        r.origin = glm::vec3(origin);
        r.dir = glm::vec3(target - dvec3(r.origin));
        classify(mesh, r);
        rays.push_back(std::move(r));
    }
    return rays;
}

// Runs every ray against its candidates with every method; tallies per method.
std::vector<Tally> score(const Mesh& mesh, const std::vector<AimedRay>& rays) {
    std::vector<gpu::TestQuery> queries;
    for (const MethodName& m : kTriangleMethods)
        for (const AimedRay& r : rays)
            for (uint32_t t : r.candidates) {
                const auto& tri = mesh.triangles[t];
                queries.push_back(test::triangleQuery(r.origin, r.dir, mesh.vertices[tri[0]], mesh.vertices[tri[1]],
                                                      mesh.vertices[tri[2]], m.value));
            }
    std::vector<gpu::TestResult> results = test::runQueries(queries);
    std::vector<Tally> tallies;
    size_t k = 0;
    for (size_t mi = 0; mi < std::size(kTriangleMethods); ++mi) {
        Tally tally;
        for (const AimedRay& r : rays) {
            int hits = 0;
            for (size_t c = 0; c < r.candidates.size(); ++c, ++k) {
                const gpu::TestResult& res = results[k];
                if (test::isHit(res)) {
                    EXPECT_TRUE(std::isfinite(res.hit.x)) << "NaN or inf t reported as a hit";
                    ++hits;
                }
            }
            if (!r.shouldHit) {
                ++tally.excluded;
                continue;
            }
            ++tally.rays;
            tally.failures += hits == 0;
            tally.doubles += r.uniqueInside && hits >= 2;
        }
        tallies.push_back(tally);
    }
    return tallies;
}

std::vector<double> offsets() { return {0.0, 1e3, 1e5}; }
std::vector<double> scales() {
    if (fullSweep()) return {1e-3, 1e-2, 1e-1, 1.0, 1e1, 1e2, 1e3};
    return {1e-3, 1.0, 1e3};
}

// Meshes whose shortest edge is under 4 float ulps of their coordinates
// collapse when rounded (e.g. a unit sphere at 1e5, whose polar edges are 0.004
// against an ulp of 0.008): not a test of the intersector; listed as skipped.
bool representable(const Mesh& mesh, double offset, double scale) {
    float magnitude = float(offset + scale);
    double ulp = double(std::nextafter(magnitude, 2 * magnitude) - magnitude);
    return shortestEdge(mesh) >= 4.0 * ulp;
}

void sweepMesh(const char* meshName, bool closed) {
    for (double offset : offsets())
        for (double scale : scales()) {
            dvec3 where = offset * glm::normalize(dvec3(1.0, 0.7, 0.4));
            Mesh mesh = closed ? uvSphere(where, scale, 100, 50) : jitteredGrid(where, scale, 60, 7);
            if (!representable(mesh, offset, scale)) {
                std::printf("mesh %s offset %g scale %g: not representable in float32, skipped\n", meshName, offset,
                            scale);
                continue;
            }
            MeshAdjacency adj = buildAdjacency(mesh);
            std::string caseSuffix = std::string(meshName) + "/" + sweepValue("offset", offset);
            for (bool fromInside : {false, true}) {
                if (fromInside && !closed) continue;
                std::vector<AimedRay> rays = aimRays(mesh, adj, scale, fromInside, raysPerPoint(450), 11);
                std::vector<Tally> tallies = score(mesh, rays);
                for (size_t mi = 0; mi < tallies.size(); ++mi) {
                    const Tally& t = tallies[mi];
                    std::string kind = fromInside ? "mesh-escape/" : "mesh-crack/";
                    record({kTriangleMethods[mi].name, kind + caseSuffix, sweepValue("scale", scale), t.rays,
                            t.failures, 0, 0, t.excluded});
                    record({kTriangleMethods[mi].name, "mesh-double-hit/" + caseSuffix + (fromInside ? "/inside" : ""),
                            sweepValue("scale", scale), t.rays, t.doubles, 0, 0, t.excluded});
                    if (kTriangleMethods[mi].value == RT_TRIANGLE_WATERTIGHT) {
                        EXPECT_EQ(t.failures, 0u) << (fromInside ? "escapes" : "cracks") << " on " << caseSuffix
                                                  << " scale " << scale;
                    }
                }
            }
        }
}

TEST(MeshCracks, WatertightHasNoCracksOrEscapesOnTheUvSphere) { sweepMesh("uv-sphere", true); }

TEST(MeshCracks, WatertightHasNoCracksOnTheJitteredGrid) { sweepMesh("jittered-grid", false); }

}  // namespace
}  // namespace rt::stability
