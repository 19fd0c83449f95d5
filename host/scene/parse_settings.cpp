// camera, render and methods: the sections that configure the whole image.
#include <cmath>
#include <optional>
#include <string_view>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "json_reader.h"
#include "methods.h"
#include "scene_sections.h"

namespace rt {

namespace {

// Below this, up is treated as parallel to the view direction: the camera basis
// built from cross(forward, up) would be noise.
constexpr double kMinUpSine = 1e-6;

}  // namespace

// camera: eye, look_at (required); up, fov_y_deg (full vertical angle, degrees).
Camera parseCamera(const Json& section, const Location& where) {
    const ObjectReader reader(section, where, {"eye", "look_at", "up", "fov_y_deg"});
    Camera camera;
    reader.readRequired("eye", camera.eye);
    reader.readRequired("look_at", camera.lookAt);
    reader.read("up", camera.up);
    reader.read("fov_y_deg", camera.fovYDeg);

    if (!(camera.fovYDeg > 0.0f && camera.fovYDeg < 180.0f)) {
        reader.at("fov_y_deg")
            .fail("expected an angle in degrees strictly between 0 and 180, found " +
                  reader.require("fov_y_deg").dump());
    }
    if (camera.eye == camera.lookAt) {
        reader.at("look_at").fail("look_at equals eye, so there is no view direction; move one of them");
    }
    const glm::dvec3 forward = glm::dvec3(camera.lookAt) - glm::dvec3(camera.eye);
    const glm::dvec3 up(camera.up);
    if (up == glm::dvec3(0.0)) reader.at("up").fail("up is the zero vector; expected a direction such as [0, 1, 0]");
    if (glm::length(glm::cross(glm::normalize(forward), glm::normalize(up))) < kMinUpSine) {
        reader.at("up").fail("up is parallel to the view direction (look_at - eye); expected a direction across it");
    }
    return camera;
}

// render: width, height (pixels), max_depth (depth of the ray tree below the
// camera ray), min_weight (path weight below which no child ray is traced),
// samples (N x N camera rays per pixel), aa_threshold (adaptive: only pixels
// that differ from a neighbour by more get N x N), background, ambient.
RenderSettings parseRender(const Json& section, const Location& where) {
    const ObjectReader reader(section, where,
                              {"width", "height", "max_depth", "min_weight", "samples", "aa_threshold", "background",
                               "ambient"});
    RenderSettings render;
    reader.readInt("width", render.width, 1, kMaxImageSide);
    reader.readInt("height", render.height, 1, kMaxImageSide);
    reader.readInt("max_depth", render.maxDepth, 0, kMaxReflectionDepth);
    reader.read("min_weight", render.minWeight);
    if (!(render.minWeight >= 0.0f && render.minWeight <= 1.0f)) {
        reader.at("min_weight").fail("expected a path weight in [0, 1], found " + reader.require("min_weight").dump());
    }
    reader.readInt("samples", render.samples, 1, kMaxSamples);
    if (reader.find("aa_threshold")) {
        float threshold = 0.0f;
        reader.read("aa_threshold", threshold);
        if (!(threshold >= 0.0f && std::isfinite(threshold))) {
            reader.at("aa_threshold")
                .fail("expected a colour difference >= 0, found " + reader.require("aa_threshold").dump());
        }
        if (render.samples == 1) {
            reader.at("aa_threshold")
                .fail("an adaptive threshold needs samples > 1 (render.samples is 1): set render.samples to the N x N "
                      "to use where pixels differ");
        }
        render.aaThreshold = threshold;
    }
    reader.readColor("background", render.background);
    reader.readColor("ambient", render.ambient);
    return render;
}

namespace {

template <class Enum>
void readMethodName(const ObjectReader& reader, std::string_view key, Enum& out,
                    std::optional<Enum> (*parse)(std::string_view), std::vector<std::string> (*names)()) {
    const Json* value = reader.find(key);
    if (value == nullptr) return;
    const std::string name = readString(*value, reader.at(key));
    const std::optional<Enum> method = parse(name);
    if (!method) reader.at(key).fail("unknown name " + quotedExcerpt(name) + "; expected one of " + quotedList(names()));
    out = *method;
}

}  // namespace

// methods: triangle, sphere, cylinder, offset, precision (names in methods.cpp);
// epsilon, the offset distance of the fixed, normal and scaled offsets.
Methods parseMethods(const Json& section, const Location& where) {
    const ObjectReader reader(section, where, {"triangle", "sphere", "cylinder", "offset", "epsilon", "precision"});
    Methods methods;
    readMethodName(reader, "triangle", methods.triangle, parseTriangleMethod, triangleMethodNames);
    readMethodName(reader, "sphere", methods.sphere, parseSphereMethod, sphereMethodNames);
    readMethodName(reader, "cylinder", methods.cylinder, parseCylinderMethod, cylinderMethodNames);
    readMethodName(reader, "offset", methods.offset, parseOffsetMethod, offsetMethodNames);
    readMethodName(reader, "precision", methods.precision, parsePrecision, precisionNames);
    reader.read("epsilon", methods.epsilon);
    if (!(methods.epsilon > 0.0f)) {
        reader.at("epsilon").fail("expected a positive distance, found " + reader.require("epsilon").dump());
    }
    return methods;
}

}  // namespace rt
