// The defaults docs/scene-format.md documents are the ones the parser gives a
// scene that leaves the keys out (their one home is scene.h): the tables of
// camera, render, lights and materials, read from the document itself.
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "scene_test_util.h"

namespace rt {
namespace {

using Values = std::vector<float>;

Values of(vec3 v) { return {v.x, v.y, v.z}; }

// A scene with every optional key of those sections left out.
const char* kMinimalScene = R"({"version": 1,
  "camera": {"eye": [0, 0, 5], "look_at": [0, 0, 0]},
  "lights": [{"type": "point", "position": [0, 5, 0]}],
  "materials": {"m": {}},
  "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "m"}]})";

// Where each documented key lands in the parsed scene.
const std::map<std::string, std::function<Values(const Scene&)>> kFields = {
    {"camera.up", [](const Scene& s) { return of(s.camera.up); }},
    {"camera.fov_y_deg", [](const Scene& s) { return Values{s.camera.fovYDeg}; }},
    {"render.width", [](const Scene& s) { return Values{float(s.render.width)}; }},
    {"render.height", [](const Scene& s) { return Values{float(s.render.height)}; }},
    {"render.max_depth", [](const Scene& s) { return Values{float(s.render.maxDepth)}; }},
    {"render.min_weight", [](const Scene& s) { return Values{s.render.minWeight}; }},
    {"render.samples", [](const Scene& s) { return Values{float(s.render.samples)}; }},
    {"render.background", [](const Scene& s) { return of(s.render.background); }},
    {"render.ambient", [](const Scene& s) { return of(s.render.ambient); }},
    {"lights.intensity", [](const Scene& s) { return of(s.lights.at(0).intensity); }},
    {"materials.ka", [](const Scene& s) { return of(s.materials.at(0).ka); }},
    {"materials.kd", [](const Scene& s) { return of(s.materials.at(0).kd); }},
    {"materials.ks", [](const Scene& s) { return of(s.materials.at(0).ks); }},
    {"materials.shininess", [](const Scene& s) { return Values{s.materials.at(0).shininess}; }},
    {"materials.reflectivity", [](const Scene& s) { return Values{s.materials.at(0).reflectivity}; }},
    {"materials.transparency", [](const Scene& s) { return Values{s.materials.at(0).transparency}; }},
    {"materials.ior", [](const Scene& s) { return Values{s.materials.at(0).ior}; }},
};

// "`[0.1, 0.1, 0.1]`" or "`45`" -> the numbers; empty for "required", "absent", ...
Values parseDefault(const std::string& cell) {
    std::string text;
    for (char c : cell)
        if (c != '`' && c != '[' && c != ']') text += c == ',' ? ' ' : c;
    std::istringstream in(text);
    Values values;
    for (float v; in >> v;) values.push_back(v);
    return in.eof() ? values : Values{};
}

// "section.key" -> the documented default, from the tables of the four sections.
std::map<std::string, Values> documentedDefaults() {
    std::ifstream docs(RT_DOCS_DIR "/scene-format.md");
    EXPECT_TRUE(docs) << RT_DOCS_DIR "/scene-format.md";
    std::map<std::string, Values> defaults;
    std::string section, line;
    while (std::getline(docs, line)) {
        if (line.rfind("## ", 0) == 0) section = line.substr(3);
        if (section != "camera" && section != "render" && section != "lights" && section != "materials") continue;
        if (line.rfind("| `", 0) != 0) continue;
        std::vector<std::string> cells;
        std::istringstream row(line.substr(1));
        for (std::string cell; std::getline(row, cell, '|');) cells.push_back(cell);
        if (cells.size() < 2) continue;
        const std::string key = cells[0].substr(cells[0].find('`') + 1, cells[0].rfind('`') - cells[0].find('`') - 1);
        if (Values v = parseDefault(cells[1]); !v.empty()) defaults[section + "." + key] = v;
    }
    return defaults;
}

TEST(DocumentedDefaults, EveryDocumentedDefaultIsTheParsersDefault) {
    const std::map<std::string, Values> documented = documentedDefaults();
    ASSERT_GE(documented.size(), 15u) << "the tables of docs/scene-format.md were not found";
    const Scene scene = test::parseText(kMinimalScene).scene;
    for (const auto& [key, values] : documented) {
        auto field = kFields.find(key);
        if (field == kFields.end()) {
            ADD_FAILURE() << key << ": documented with a default, but this test does not know its field";
            continue;
        }
        EXPECT_EQ(field->second(scene), values) << key;
    }
    for (const auto& [key, field] : kFields) EXPECT_TRUE(documented.count(key)) << key << ": no default documented";
}

}  // namespace
}  // namespace rt
