// A glTF 2.0 metallic-roughness material as a scene material (Phong and
// Whitted), for a mesh with "file_materials": true. The approximation
// (docs/scene-format.md states it for users), with F0 the specular colour at
// normal incidence, glTF 2.0 Appendix B: 0.04 for a dielectric, the base
// colour for a metal, mixed by `metallic`:
//   kd = base × (1 − metallic)                  (metals have no diffuse term)
//   ks = F0 = 0.04 × (1 − metallic) + base × metallic
//   shininess = 2 / α² − 2, α = roughness² (glTF's α; the Phong exponent of
//     equal highlight width, Walter et al. 2007 §5.2), at most kMaxGltfShininess
//   reflectivity = max(F0) × (1 − roughness)    (a mirror only when smooth)
//   ka = 0.1 × base                             (the scene's default ambient share)
//   transparency = KHR_materials_transmission's factor; ior = KHR_materials_ior's (1.5)
// The base colour's alpha (coverage, not refraction) and emission are not used.
#pragma once

#include <string>

#include "mesh_module.h"
#include "scene.h"

namespace rt {

// A perfectly smooth surface's exponent is infinite; this one is a mirror
// highlight at any image size the renderer makes.
constexpr float kMaxGltfShininess = 10000.0f;

// The scene material for `source`, its Material::file set to `fileName`.
// Returns an empty string in `problem` when the parameters lie in glTF's
// ranges (each factor in [0, 1], ior >= 1 or 0), else why not.
Material materialFromGltf(const FileMaterialParameters& source, const std::string& fileName, std::string& problem);

}  // namespace rt
