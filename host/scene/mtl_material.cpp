#include "mtl_material.h"

#include <algorithm>
#include <cmath>

namespace rt {
namespace {

color colorOf(const tinyobj::real_t (&c)[3]) { return {float(c[0]), float(c[1]), float(c[2])}; }

bool illumReflects(int illum) { return illum >= 3 && illum <= 8; }

}  // namespace

Material materialFromMtl(const tinyobj::material_t& source, const std::string& objName, std::string& problem) {
    Material m;
    m.name = source.name;
    m.file = objName;
    m.ka = colorOf(source.ambient);
    m.kd = colorOf(source.diffuse);
    m.ks = colorOf(source.specular);
    m.shininess = float(source.shininess);
    m.ior = source.ior > 0 ? float(source.ior) : 1.0f;
    m.transparency = 1.0f - float(source.dissolve);
    m.reflectivity = illumReflects(source.illum) ? std::max({m.ks.x, m.ks.y, m.ks.z}) : 0.0f;
    problem.clear();
    for (const auto& [key, value] : {std::pair{"Ka", m.ka}, std::pair{"Kd", m.kd}, std::pair{"Ks", m.ks}})
        if (!(value.x >= 0 && value.y >= 0 && value.z >= 0 && std::isfinite(value.x + value.y + value.z)))
            problem = std::string(key) + " must be finite colour components >= 0";
    if (!(m.shininess >= 0)) problem = "Ns must be an exponent >= 0";
    if (!(m.transparency >= 0 && m.transparency <= 1)) problem = "d (or Tr) must be in [0, 1]";
    if (!(m.reflectivity <= 1)) problem = "Ks must be <= 1 where illum " + std::to_string(source.illum) +
                                          " makes it the reflectivity";
    if (!std::isfinite(m.ior)) problem = "Ni must be a finite index of refraction";
    return m;
}

bool mtlHasTextureMaps(const tinyobj::material_t& source) {
    for (const std::string* name : {&source.ambient_texname, &source.diffuse_texname, &source.specular_texname,
                                    &source.specular_highlight_texname, &source.bump_texname,
                                    &source.displacement_texname, &source.alpha_texname, &source.reflection_texname})
        if (!name->empty()) return true;
    return false;
}

}  // namespace rt
