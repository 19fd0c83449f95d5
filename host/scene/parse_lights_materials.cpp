// lights and materials: what objects refer to and are lit by.
#include <cmath>
#include <span>
#include <string_view>

#include "json_reader.h"
#include "scene_sections.h"

namespace rt {

namespace {

// type "point": position (required), intensity (colour, I_p).
PointLight parsePointLight(const Json& entry, const Location& where) {
    const ObjectReader reader(entry, where, {"type", "position", "intensity"});
    PointLight light;
    reader.readRequired("position", light.position);
    reader.readColor("intensity", light.intensity);
    return light;
}

struct LightKind {
    std::string_view type;
    PointLight (*parse)(const Json& entry, const Location& where);
};
constexpr LightKind kLightKinds[] = {{"point", parsePointLight}};

}  // namespace

std::vector<PointLight> parseLights(const Json& section, const Location& where) {
    requireArray(section, where);
    std::vector<PointLight> lights;
    for (std::size_t i = 0; i < section.size(); ++i) {
        const LightKind& kind = readKind<LightKind>(kLightKinds, section[i], where.index(i), "light");
        lights.push_back(kind.parse(section[i], where.index(i)));
    }
    return lights;
}

// Each entry "name": {ka, kd, ks (colours), shininess (Phong exponent, >= 0),
// reflectivity (mirror weight kr in [0, 1]), transparency (refraction weight kt
// in [0, 1]), ior (index of refraction against air, > 0)}. Order in
// Scene::materials is file order.
std::vector<Material> parseMaterials(const Json& section, const Location& where) {
    requireObject(section, where);
    std::vector<Material> materials;
    for (const auto& [name, entry] : section.items()) {
        const ObjectReader reader(entry, where.key(name), {"ka", "kd", "ks", "shininess", "reflectivity", "transparency", "ior"});
        Material material;
        material.name = name;
        reader.readColor("ka", material.ka);
        reader.readColor("kd", material.kd);
        reader.readColor("ks", material.ks);
        reader.read("shininess", material.shininess);
        reader.read("reflectivity", material.reflectivity);
        reader.read("transparency", material.transparency);
        reader.read("ior", material.ior);
        if (material.shininess < 0.0f) {
            reader.at("shininess").fail("expected an exponent >= 0, found " + reader.require("shininess").dump());
        }
        if (!(material.reflectivity >= 0.0f && material.reflectivity <= 1.0f)) {
            reader.at("reflectivity")
                .fail("expected a value in [0, 1], found " + reader.require("reflectivity").dump());
        }
        if (!(material.transparency >= 0.0f && material.transparency <= 1.0f)) {
            reader.at("transparency")
                .fail("expected a value in [0, 1], found " + reader.require("transparency").dump());
        }
        if (!(material.ior > 0.0f && std::isfinite(material.ior))) {
            reader.at("ior").fail("expected an index of refraction > 0, found " + reader.require("ior").dump());
        }
        materials.push_back(std::move(material));
    }
    return materials;
}

}  // namespace rt
