// The glTF metallic-roughness -> Phong/Whitted approximation
// (gltf_material.h), checked at the ends of each parameter's range, where the
// glTF model itself says what the surface is: a metal has no diffuse term
// and reflects its base colour, a dielectric's specular colour is 4 %
// (glTF 2.0 Appendix B), roughness 1 has no highlight and no mirror.
#include <gtest/gtest.h>

#include "gltf_material.h"

namespace rt {
namespace {

FileMaterialParameters parameters(color base, float metallic, float roughness) {
    FileMaterialParameters p;
    p.name = "m";
    p.baseColor[0] = base.x, p.baseColor[1] = base.y, p.baseColor[2] = base.z;
    p.metallic = metallic;
    p.roughness = roughness;
    return p;
}

Material mapped(const FileMaterialParameters& p) {
    std::string problem;
    Material m = materialFromGltf(p, "model.gltf", problem);
    EXPECT_EQ(problem, "");
    return m;
}

TEST(GltfMaterial, SmoothishMetalHasNoDiffuseAndReflectsItsBaseColour) {
    const color gold(1.0f, 0.8f, 0.3f);
    const Material m = mapped(parameters(gold, 1.0f, 0.2f));
    EXPECT_EQ(m.kd, color(0.0f));
    EXPECT_EQ(m.ks, gold);
    // alpha = 0.2^2 = 0.04; 2 / alpha^2 - 2 = 1248.
    EXPECT_NEAR(m.shininess, 1248.0f, 0.05f);
    EXPECT_FLOAT_EQ(m.reflectivity, 1.0f * 0.8f);
    EXPECT_EQ(m.file, "model.gltf");
    EXPECT_EQ(m.name, "m");
}

TEST(GltfMaterial, RoughDielectricIsDiffuseWithFourPercentSpecularAndNoMirror) {
    const color red(0.8f, 0.0f, 0.0f);
    const Material m = mapped(parameters(red, 0.0f, 1.0f));
    EXPECT_EQ(m.kd, red);
    EXPECT_EQ(m.ks, color(0.04f));
    EXPECT_EQ(m.shininess, 0.0f);
    EXPECT_EQ(m.reflectivity, 0.0f);
    EXPECT_EQ(m.transparency, 0.0f);
    EXPECT_EQ(m.ior, 1.5f);
}

TEST(GltfMaterial, PerfectlySmoothIsCappedAndTransmissionAndIorCarryOver) {
    FileMaterialParameters p = parameters(color(1.0f), 0.0f, 0.0f);
    p.transmission = 0.9f;
    p.ior = 1.33f;
    const Material m = mapped(p);
    EXPECT_EQ(m.shininess, kMaxGltfShininess);
    EXPECT_FLOAT_EQ(m.reflectivity, 0.04f);
    EXPECT_EQ(m.transparency, 0.9f);
    EXPECT_EQ(m.ior, 1.33f);
    p.ior = 0.0f;  // KHR_materials_ior: no refraction
    EXPECT_EQ(mapped(p).ior, 1.0f);
}

TEST(GltfMaterial, FactorsOutsideTheirRangeAreProblems) {
    std::string problem;
    materialFromGltf(parameters(color(1.0f), 1.5f, 0.5f), "f.gltf", problem);
    EXPECT_EQ(problem, "metallicFactor must be in [0, 1]");
    materialFromGltf(parameters(color(2.0f, 0.0f, 0.0f), 0.0f, 0.5f), "f.gltf", problem);
    EXPECT_EQ(problem, "baseColorFactor must be in [0, 1]");
    FileMaterialParameters p = parameters(color(1.0f), 0.0f, 0.5f);
    p.ior = 0.5f;
    materialFromGltf(p, "f.gltf", problem);
    EXPECT_EQ(problem, "ior must be 0 or a finite index >= 1");
}

}  // namespace
}  // namespace rt
