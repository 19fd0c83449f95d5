// One parser per top-level section of a version-1 scene file. Each starts from
// the default-constructed struct of scene.h, so defaults are written only there.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "json_document.h"
#include "scene.h"
#include "scene_location.h"

namespace rt {

Camera parseCamera(const Json& section, const Location& where);
RenderSettings parseRender(const Json& section, const Location& where);
Methods parseMethods(const Json& section, const Location& where);
std::vector<PointLight> parseLights(const Json& section, const Location& where);
std::vector<Material> parseMaterials(const Json& section, const Location& where);

// Appends the objects to scene's geometry arrays; material names resolve
// against scene.materials, which must already be parsed, and mesh files
// against baseDir. Degenerate geometry is kept and reported in warnings.
void parseObjects(const Json& section, const Location& where, const std::filesystem::path& baseDir, Scene& scene,
                  std::vector<std::string>& warnings);

}  // namespace rt
