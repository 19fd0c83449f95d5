#include "gltf_material.h"

#include <algorithm>
#include <cmath>

namespace rt {

Material materialFromGltf(const FileMaterialParameters& source, const std::string& fileName, std::string& problem) {
    problem.clear();
    auto unit = [](float v) { return v >= 0.0f && v <= 1.0f; };
    for (int k = 0; k < 4; ++k)
        if (!unit(source.baseColor[k])) problem = "baseColorFactor must be in [0, 1]";
    if (!unit(source.metallic)) problem = "metallicFactor must be in [0, 1]";
    if (!unit(source.roughness)) problem = "roughnessFactor must be in [0, 1]";
    if (!unit(source.transmission)) problem = "transmissionFactor must be in [0, 1]";
    if (!(source.ior == 0.0f || (source.ior >= 1.0f && std::isfinite(source.ior))))
        problem = "ior must be 0 or a finite index >= 1";

    const color base(source.baseColor[0], source.baseColor[1], source.baseColor[2]);
    const float metal = source.metallic;
    const color f0 = color(0.04f) * (1.0f - metal) + base * metal;
    const float alpha = source.roughness * source.roughness;
    Material m;
    m.name = source.name;
    m.file = fileName;
    m.ka = 0.1f * base;
    m.kd = base * (1.0f - metal);
    m.ks = f0;
    m.shininess = alpha > 0.0f ? std::min(2.0f / (alpha * alpha) - 2.0f, kMaxGltfShininess) : kMaxGltfShininess;
    m.reflectivity = std::max({f0.x, f0.y, f0.z}) * (1.0f - source.roughness);
    m.transparency = source.transmission;
    m.ior = source.ior == 0.0f ? 1.0f : source.ior;  // KHR_materials_ior: 0 means no refraction
    return m;
}

}  // namespace rt
