// Typed, checked reads from the JSON tree. Each failure names the JSON path and
// says what was expected and what was found.
#pragma once

#include <array>
#include <cfloat>
#include <cmath>
#include <initializer_list>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "json_document.h"
#include "scene.h"
#include "scene_location.h"

namespace rt {

// What a value is, for "found ..." in messages: "the number 2.5",
// "the string \"abc\"", "an array of 2 elements", "null", ...
std::string describeValue(const Json& value);

// "\"a\", \"b\", \"c\"": the valid choices in a message.
std::string quotedList(const std::vector<std::string>& names);

float readFloat(const Json& value, const Location& where);                // any number a float can hold, 0 or not rounding to 0
// readFloat's rule without the message: nullopt for a number it rejects.
// Inline: the objects' fast path calls it for every coordinate.
inline std::optional<float> floatOfNumber(double number) {
    // The GPU works in float; a value that would become infinity there is rejected.
    if (!(std::fabs(number) <= FLT_MAX)) return std::nullopt;
    const float rounded = static_cast<float>(number);
    if (rounded == 0.0f && number != 0.0) return std::nullopt;
    return rounded;
}
vec3 readVec3(const Json& value, const Location& where);                  // [x, y, z]
color readColor(const Json& value, const Location& where);                // [r, g, b], each >= 0
int readInt(const Json& value, const Location& where, int min, int max);  // integral value in [min, max]
bool readBool(const Json& value, const Location& where);
std::string readString(const Json& value, const Location& where);
void requireObject(const Json& value, const Location& where);
void requireArray(const Json& value, const Location& where);

// One JSON object whose allowed keys are fixed up front: construction rejects
// any other key (suggesting the closest allowed one), so a typo in an optional
// key is never silently ignored. The read* members leave `out` untouched when
// the key is absent, so the default stays the one in scene.h.
class ObjectReader {
public:
    ObjectReader(const Json& object, Location where, std::initializer_list<std::string_view> allowedKeys);

    Location at(std::string_view key) const { return where_.key(key); }

    const Json* find(std::string_view key) const;  // nullptr when absent
    const Json& require(std::string_view key) const;

    void read(std::string_view key, float& out) const;
    void read(std::string_view key, vec3& out) const;
    void read(std::string_view key, bool& out) const;
    void readColor(std::string_view key, color& out) const;
    void readInt(std::string_view key, int& out, int min, int max) const;

    template <class T>
    void readRequired(std::string_view key, T& out) const {
        require(key);
        read(key, out);
    }

private:
    const Json& object_;
    Location where_;
    // A fixed array, not a vector: one reader per scene object, a million times.
    static constexpr std::size_t kMaxKeys = 12;
    std::array<std::string_view, kMaxKeys> allowedKeyStore_;
    std::size_t allowedKeyCount_ = 0;
    std::span<const std::string_view> allowedKeyList() const { return {allowedKeyStore_.data(), allowedKeyCount_}; }
};

// For sections whose entries are a small dispatch on "type" (objects, lights):
// checks entry is an object and returns the kind whose .type names its type.
template <class Kind>
const Kind& readKind(std::span<const Kind> kinds, const Json& entry, const Location& where, std::string_view what) {
    requireObject(entry, where);
    auto names = [&kinds] {  // only for messages: built once per entry, it cost an allocation per object
        std::vector<std::string> list;
        for (const Kind& kind : kinds) list.emplace_back(kind.type);
        return quotedList(list);
    };
    const auto type = entry.find("type");
    if (type == entry.end()) where.fail("missing required key \"type\"; expected one of " + names());
    const std::string name = readString(*type, where.key("type"));
    for (const Kind& kind : kinds) {
        if (kind.type == name) return kind;
    }
    where.key("type").fail("unknown " + std::string(what) + " type " + quotedExcerpt(name) + "; expected one of " + names());
}

}  // namespace rt
