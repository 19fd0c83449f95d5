// An OBJ's own materials (its .mtl, Wavefront's Phong and Whitted model) as
// scene materials, for a mesh with "file_materials": true. The mapping
// (docs/scene-format.md states it for users):
//   Ka, Kd, Ks -> ka, kd, ks;  Ns -> shininess;  Ni -> ior (1, no bending,
//   where absent or <= 0, as exporters write for opaque surfaces);
//   transparency = 1 - d (tinyobjloader turns Tr into d = 1 - Tr);
//   reflectivity = the largest component of Ks for the illum modes whose
//   reflection is on (3 to 8, MTL spec "illum"), else 0.
#pragma once

#include <string>

#include <tiny_obj_loader.h>

#include "scene.h"

namespace rt {

// The scene material for `source`, its Material::file set to `objName`: a
// name apart from the scene's own (which objects look up before any mesh is
// read, so a file's material never answers to a scene name). Returns an empty string in `problem` when the values fit the
// scene's ranges, else why not.
Material materialFromMtl(const tinyobj::material_t& source, const std::string& objName, std::string& problem);

// Whether the material names a texture map (map_*, bump, disp, decal, refl),
// which the renderer ignores.
bool mtlHasTextureMaps(const tinyobj::material_t& source);

}  // namespace rt
