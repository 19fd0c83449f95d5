// Mesh objects: OBJ loading (obj_text.cpp), the transform order, smooth
// normals, and every bad-mesh case with the file and line in the message.
#include <cmath>
#include <filesystem>
#include <fstream>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "scene_loader.h"
#include "scene_test_util.h"

namespace rt::test {
namespace {

namespace fs = std::filesystem;

class MeshTest : public ::testing::Test {
protected:
    fs::path dir = fs::temp_directory_path() / ("rt_mesh_test_" + std::to_string(::getpid()));
    void SetUp() override { fs::create_directories(dir); }
    void TearDown() override { fs::remove_all(dir); }

    void writeObj(const std::string& name, const std::string& text) { std::ofstream(dir / name) << text; }

    LoadedScene load(const std::string& meshObject) {
        std::string scene = R"({"camera": {"eye": [0, 0, -5], "look_at": [0, 0, 0]}, "materials": {"m": {}},
                                "objects": [)" + meshObject + "]}";
        return parseScene(scene, "scene.json", dir);
    }

    std::string errorFor(const std::string& meshObject) {
        return sceneErrorOf([&] { load(meshObject); }, "for " + meshObject);
    }
};

const char* kQuad = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";

TEST_F(MeshTest, QuadIsTriangulatedIntoTwoTrianglesCoveringIt) {
    writeObj("quad.obj", kQuad);
    Scene s = load(R"({"type": "mesh", "file": "quad.obj", "material": "m"})").scene;
    ASSERT_EQ(s.triangles.size(), 2u);
    float area = 0.0f;
    for (const Triangle& t : s.triangles) {
        vec3 n = glm::cross(t.v1 - t.v0, t.v2 - t.v0);
        area += 0.5f * glm::length(n);
        EXPECT_EQ(n.x, 0.0f);
        EXPECT_EQ(n.y, 0.0f);
        for (vec3 v : {t.v0, t.v1, t.v2}) EXPECT_TRUE((v.x == 0 || v.x == 1) && (v.y == 0 || v.y == 1) && v.z == 0);
        EXPECT_EQ(t.normals, -1);  // flat unless "smooth"
    }
    EXPECT_FLOAT_EQ(area, 1.0f);  // the unit quad, no overlap, no gap
}

// A concave polygon: an L of six corners, area 3 (three unit squares).
// Any triangulation of a simple polygon of n corners has n - 2 triangles
// covering it once; tinyobjloader's ear clipper (which split faces before
// obj_text.cpp) stopped early on such shapes and dropped triangles.
TEST_F(MeshTest, ConcavePolygonIsCoveredByCornersMinusTwoTriangles) {
    writeObj("ell.obj", "v 0 0 0\nv 2 0 0\nv 2 1 0\nv 1 1 0\nv 1 2 0\nv 0 2 0\nf 1 2 3 4 5 6\n"
                        "v 0 0 1\nv 3 0 1\nv 3 1 1\nv 2 0.5 1\nv 1 1 1\nv 0 1 1\nf 7 8 9 10 11 12\n");
    Scene s = load(R"({"type": "mesh", "file": "ell.obj", "material": "m"})").scene;
    ASSERT_EQ(s.triangles.size(), 8u);
    float area[2] = {0.0f, 0.0f};
    for (const Triangle& t : s.triangles) area[t.v0.z == 1.0f] += 0.5f * glm::length(glm::cross(t.v1 - t.v0, t.v2 - t.v0));
    EXPECT_FLOAT_EQ(area[0], 3.0f);
    // The notched strip: the 3 x 1 rectangle less the triangle (1,1) (2,0.5) (3,1), of area 0.5.
    EXPECT_FLOAT_EQ(area[1], 2.5f);
}

// Scale, then rotate about x, y, z in that order, then translate: the vertex
// (1, 0, 0) scaled by 2 is (2, 0, 0); rotating 90° about z gives (0, 2, 0);
// the x rotation before it would have left it alone; translation adds.
TEST_F(MeshTest, TransformAppliesScaleThenRotationsXYZThenTranslation) {
    writeObj("quad.obj", kQuad);
    Scene s = load(R"({"type": "mesh", "file": "quad.obj", "material": "m", "scale": 2,
                       "rotate_deg": [90, 0, 90], "translate": [10, 20, 30]})").scene;
    // (1,0,0) -> scale (2,0,0) -> Rx(90) (2,0,0) -> Rz(90) (0,2,0) -> +t (10,22,30).
    vec3 v1 = s.triangles[0].v1;
    EXPECT_NEAR(v1.x, 10.0f, 1e-5f);
    EXPECT_NEAR(v1.y, 22.0f, 1e-5f);
    EXPECT_NEAR(v1.z, 30.0f, 1e-5f);
    // (0,1,0) -> scale (0,2,0) -> Rx(90) (0,0,2) -> Rz(90) (0,0,2) -> +t (10,20,32).
    vec3 v3 = s.triangles[1].v2;
    EXPECT_NEAR(v3.x, 10.0f, 1e-5f);
    EXPECT_NEAR(v3.y, 20.0f, 1e-5f);
    EXPECT_NEAR(v3.z, 32.0f, 1e-5f);
}

TEST_F(MeshTest, NonUniformScaleTransformsSmoothNormalsByTheInverseTranspose) {
    // A 45° face: its normal (1,1,0)/√2; scaling x by 2 tilts it to (1,2,0)/√5.
    writeObj("tilt.obj", "v 0 0 0\nv 1 -1 0\nv 0 0 1\nvn 0.70710678 0.70710678 0\nf 1//1 2//1 3//1\n");
    Scene s = load(R"({"type": "mesh", "file": "tilt.obj", "material": "m", "scale": [2, 1, 1], "smooth": true})").scene;
    ASSERT_EQ(s.vertexNormals.size(), 1u);
    ASSERT_EQ(s.triangles[0].normals, 0);
    vec3 n = s.vertexNormals[0].n0;
    EXPECT_NEAR(n.x, 1.0f / std::sqrt(5.0f), 1e-5f);
    EXPECT_NEAR(n.y, 2.0f / std::sqrt(5.0f), 1e-5f);
    // The transformed normal is still perpendicular to the transformed face.
    const Triangle& t = s.triangles[0];
    EXPECT_NEAR(glm::dot(n, t.v1 - t.v0), 0.0f, 1e-5f);
    EXPECT_NEAR(glm::dot(n, t.v2 - t.v0), 0.0f, 1e-5f);
}

TEST_F(MeshTest, ShippedModelLoadsWithItsTriangleCount) {
    LoadedScene loaded = loadSceneFile(fs::path(RT_SCENES_DIR) / "mesh_knot.json");
    EXPECT_EQ(loaded.scene.triangles.size(), 102400u + 2u);  // the knot plus the floor
    EXPECT_EQ(loaded.scene.vertexNormals.size(), 102400u);
}

TEST_F(MeshTest, BadMeshesNameTheFileAndWhatIsWrong) {
    struct Case {
        const char* obj;
        const char* expected;
    };
    const Case cases[] = {
        {"v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n", "bad.obj:2: vertex coordinate \"nan\" is not a finite number"},
        {"v 0 0 0\nv 1 0 0\nv 0 1 inf\nf 1 2 3\n", "bad.obj:3: vertex coordinate \"inf\""},
        {"v 0 0 0\nv 1 0 0\nv 0 1 1e999\nf 1 2 3\n", "bad.obj:3: vertex coordinate \"1e999\""},
        {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n",
         "bad.obj:4: vertex index \"7\" is out of range: the file has 3 vertices, numbered from 1"},
        {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -9\n",
         "bad.obj:4: vertex index \"-9\" is out of range: counting back, only 3 vertices come before it"},
        // atoi wraps these onto vertex 3 (2^32 + 3, 2^63 - 1, 2^64 - 1): each must be refused in full.
        {"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 4294967299\n", "bad.obj:5: vertex index \"4294967299\" is out of range"},
        {"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 9223372036854775807\n", "bad.obj:5: vertex index"},
        {"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 18446744073709551615\n", "bad.obj:5: vertex index"},
        {"v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//4294967297\n", "bad.obj:5: normal index"},
        {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n", "bad.obj:4: vertex index \"0\" is out of range"},
        {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3x\n", "bad.obj:4: vertex index \"3x\" is not a whole number"},
        // A positive index may name a vertex defined later; past the whole
        // file's count it is the first error, before a later line's own.
        {"f 1 2 9\nv 0 0 0\nv 1 0 0\nv 0 1 0\n",
         "bad.obj:1: vertex index \"9\" is out of range: the file has 3 vertices, numbered from 1"},
        {"f 1 2 9\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv nan 0 0\n", "bad.obj:1: vertex index \"9\" is out of range"},
        {"v 0 0 0\nf 1 2 3 4\nv 1 0 0\nv 0 1 0\nf 1 2\n", "bad.obj:2: vertex index \"4\" is out of range"},
        {"f 1/2 2/1 3/1\nvt 0 0\nv 0 0 0\nv 1 0 0\nv 0 1 0\n",
         "bad.obj:1: texture coordinate index \"2\" is out of range: the file has 1 texture coordinate, numbered from 1"},
        {"v 0 0 0\nv 1 0 0\nf 1 2 3\nf 1 2 -99999999999999999999\nv 0 1 0\n",
         "bad.obj:4: vertex index \"-99999999999999999999\" is out of range: the file has 3 vertices"},
        // Errors tinyobjloader reported without a line: a face of two corners.
        {"v 0 0 0\nv 1 0 0\nv 0 1 0\n\nf 1 2\n", "bad.obj:5: a face needs at least 3 corners, found 2"},
        {"v 0 0 0\nv 1 0 0\n", "bad.obj: the mesh has no faces"},
        {"", "bad.obj: the mesh has no faces"},
    };
    for (const Case& c : cases) {
        writeObj("bad.obj", c.obj);
        std::string message = errorFor(R"({"type": "mesh", "file": "bad.obj", "material": "m"})");
        EXPECT_NE(message.find("scene.json: objects[0].file: "), std::string::npos) << message;
        EXPECT_NE(message.find(c.expected), std::string::npos) << message;
    }
}

TEST_F(MeshTest, FacesMayNameVerticesDefinedAfterThem) {
    writeObj("later.obj", "f 1 2 3\nf -1 -2 -3\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 3 2 1\n");
    // The second face counts back from the vertices before it (none): refused.
    EXPECT_NE(errorFor(R"({"type": "mesh", "file": "later.obj", "material": "m"})")
                  .find("later.obj:2: vertex index \"-1\" is out of range: counting back, only 0 vertices come before it"),
              std::string::npos);
    writeObj("later.obj", "f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 3 2 1\n");
    const Scene s = load(R"({"type": "mesh", "file": "later.obj", "material": "m"})").scene;
    ASSERT_EQ(s.triangles.size(), 2u);
    EXPECT_EQ(s.triangles[0].v1, vec3(1, 0, 0));
    EXPECT_EQ(s.triangles[1].v0, vec3(0, 1, 0));
}

// On 31cd6c6 both were refused ("material [ 'Red' ] not found in .mtl"): an
// exporter's OBJ names its materials, and without its .mtl (or with one
// that lacks a name) the scene's material covers the mesh, with a warning.
TEST_F(MeshTest, MissingMtlAndUndefinedUsemtlAreWarningsAndTheSceneMaterialCoversTheMesh) {
    writeObj("named.obj", std::string("mtllib absent.mtl\nusemtl Red\n") + kQuad);
    LoadedScene loaded = load(R"({"type": "mesh", "file": "named.obj", "material": "m"})");
    ASSERT_EQ(loaded.scene.triangles.size(), 2u);
    for (const Triangle& t : loaded.scene.triangles) EXPECT_EQ(loaded.scene.materials[t.material].name, "m");
    ASSERT_EQ(loaded.warnings.size(), 2u);
    EXPECT_NE(loaded.warnings[0].find("objects[0].file: named.obj: mtllib absent.mtl: no such material file"),
              std::string::npos)
        << loaded.warnings[0];
    EXPECT_NE(loaded.warnings[1].find("usemtl 'Red' names no material"), std::string::npos) << loaded.warnings[1];

    writeObj("absent.mtl", "newmtl Red\nKd 1 0 0\n");
    EXPECT_TRUE(load(R"({"type": "mesh", "file": "named.obj", "material": "m"})").warnings.empty());
}

// The MTL model's terms map one to one (mtl_material.h): expectations from
// the file's own numbers. The first face has no usemtl, so "material" covers it.
TEST_F(MeshTest, FileMaterialsMapMtlTermsPerFace) {
    writeObj("lit.mtl", "newmtl Glass\nKa 0.1 0.2 0.3\nKd 0.4 0.5 0.6\nKs 0.7 0.2 0.1\nNs 40\nNi 1.33\nd 0.25\n"
                        "illum 3\nmap_Kd glass.png\n"
                        "newmtl Matte\nKd 1 1 1\nTr 0.1\nillum 2\n");
    writeObj("lit.obj", "mtllib lit.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nusemtl Glass\nf 1 3 4\n"
                        "usemtl Matte\nf 2 3 4\n");
    LoadedScene loaded = load(R"({"type": "mesh", "file": "lit.obj", "material": "m", "file_materials": true})");
    const Scene& s = loaded.scene;
    ASSERT_EQ(s.triangles.size(), 3u);
    ASSERT_EQ(s.materials.size(), 3u);  // m, then the file's two
    EXPECT_EQ(s.materials[s.triangles[0].material].name, "m");
    const Material& glass = s.materials[s.triangles[1].material];
    EXPECT_EQ(glass.name, "Glass");
    EXPECT_EQ(glass.file, "lit.obj");
    EXPECT_EQ(glass.ka, color(0.1f, 0.2f, 0.3f));
    EXPECT_EQ(glass.kd, color(0.4f, 0.5f, 0.6f));
    EXPECT_EQ(glass.ks, color(0.7f, 0.2f, 0.1f));
    EXPECT_EQ(glass.shininess, 40.0f);
    EXPECT_FLOAT_EQ(glass.ior, 1.33f);
    EXPECT_FLOAT_EQ(glass.transparency, 0.75f);  // 1 - d
    EXPECT_FLOAT_EQ(glass.reflectivity, 0.7f);   // illum 3 reflects: the largest of Ks
    const Material& matte = s.materials[s.triangles[2].material];
    EXPECT_FLOAT_EQ(matte.transparency, 0.1f);  // Tr is the transparency itself
    EXPECT_EQ(matte.reflectivity, 0.0f);        // illum 2 has no reflection
    EXPECT_EQ(matte.ior, 1.0f);                 // no Ni: the MTL default, no bending
    ASSERT_EQ(loaded.warnings.size(), 1u);
    EXPECT_NE(loaded.warnings[0].find("lit.obj: its .mtl names texture maps (map_*), which are ignored"),
              std::string::npos);
}

TEST_F(MeshTest, FileMaterialsMakeAMissingMtlOrUndefinedUsemtlAnError) {
    writeObj("named.obj", std::string("mtllib absent.mtl\nusemtl Red\n") + kQuad);
    const char* mesh = R"({"type": "mesh", "file": "named.obj", "material": "m", "file_materials": true})";
    EXPECT_NE(errorFor(mesh).find("named.obj: mtllib absent.mtl: no such material file"), std::string::npos)
        << errorFor(mesh);
    writeObj("absent.mtl", "newmtl Blue\nKd 0 0 1\n");
    EXPECT_NE(errorFor(mesh).find("named.obj: usemtl 'Red' names no material of its .mtl"), std::string::npos)
        << errorFor(mesh);
    writeObj("absent.mtl", "newmtl Red\nKd -1 0 0\n");
    EXPECT_NE(errorFor(mesh).find("material \"Red\" of its .mtl: Kd must be"), std::string::npos) << errorFor(mesh);
}

TEST_F(MeshTest, ContentOfAnotherFormatNamedObjIsRefusedNamingBoth) {
    writeObj("cube.obj", "ply\nformat ascii 1.0\nelement vertex 0\nend_header\n");
    EXPECT_NE(errorFor(R"({"type": "mesh", "file": "cube.obj", "material": "m"})")
                  .find("cube.obj: the content is a PLY file (.ply), not an OBJ file (.obj) as its extension says"),
              std::string::npos);
}

TEST_F(MeshTest, FileAndOptionMistakes) {
    writeObj("quad.obj", kQuad);
    EXPECT_NE(errorFor(R"({"type": "mesh", "file": "missing.obj", "material": "m"})").find("missing.obj: no such mesh file"),
              std::string::npos);
    fs::create_directories(dir / "folder.obj");
    EXPECT_NE(errorFor(R"({"type": "mesh", "file": "folder.obj", "material": "m"})").find("is a directory"),
              std::string::npos);
    EXPECT_NE(errorFor(R"({"type": "mesh", "file": "quad.obj", "material": "m", "smooth": true})")
                  .find("quad.obj:5: \"smooth\": true needs a vertex normal (vn) at every corner"),
              std::string::npos);
    // 31cd6c6 said ": is a directory" (the scene's folder).
    EXPECT_NE(errorFor(R"({"type": "mesh", "file": "", "material": "m"})")
                  .find("objects[0].file: empty path; expected the path of an .obj file"),
              std::string::npos);
    EXPECT_NE(errorFor(R"({"type": "mesh", "file": "quad.obj", "material": "m", "scale": 0})").find("objects[0].scale"),
              std::string::npos);
    EXPECT_NE(errorFor(R"({"type": "mesh", "file": "quad.obj", "material": "m", "scael": 2})").find("did you mean \"scale\""),
              std::string::npos);
    EXPECT_NE(errorFor(R"({"type": "mesh", "material": "m"})").find("\"file\""), std::string::npos);
}

}  // namespace
}  // namespace rt::test
