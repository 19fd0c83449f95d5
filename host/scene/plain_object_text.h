// The fast path of "objects": an entry read straight from its JSON text,
// without a tree, when it is a plain sphere, triangle or cylinder. It takes
// only text that the tree path reads to the same values with no error and no
// warning of the reader's own; anything else (an unknown, duplicate or
// missing key, a wrong type, a string with an escape, a number a float cannot
// hold, a syntax error) is left to the tree path, whose messages stay the
// only ones. Rules about the values (radius > 0, the material exists, zero
// area) are the object parsers' (parse_objects.cpp).
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string_view>

#include "scene.h"

namespace rt {

struct PlainObject {
    enum class Kind { Sphere, Triangle, Cylinder };
    Kind kind = Kind::Sphere;
    // sphere: center; triangle: v0, v1, v2; cylinder: base, top.
    std::array<point3, 3> points{};
    float radius = 0.0f;            // sphere, cylinder
    std::optional<bool> caps;       // cylinder, when given
    std::string_view material;      // its text as written: a plain string has no escapes
    std::size_t length = 0;         // bytes from '{' to '}' inclusive
};

// Reads the JSON object that starts at text[0], if it is plain as above.
std::optional<PlainObject> readPlainObject(std::string_view text);

}  // namespace rt
