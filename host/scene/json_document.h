// Scene text -> JSON tree, with every syntax-level problem reported as
// "<file>: <line>:<column>: <message>".
#pragma once

#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace rt {

// ordered_json keeps keys in file order, which is the order of Scene::materials.
using Json = nlohmann::ordered_json;

// Accepts and skips one leading UTF-8 byte order mark. Rejects text that is not
// well-formed UTF-8 anywhere (not only inside strings), empty or blank text,
// JSON syntax errors, numbers that overflow a double (1e999) and duplicate keys
// in one object (which nlohmann-json would otherwise resolve silently).
Json parseJsonDocument(std::string_view text, const std::string& file);

}  // namespace rt
