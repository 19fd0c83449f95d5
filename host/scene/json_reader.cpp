#include "json_reader.h"

#include <algorithm>
#include <cfloat>
#include <cmath>

#include "error.h"
#include "key_suggestion.h"

namespace rt {

std::string describeValue(const Json& value) {
    switch (value.type()) {
        case Json::value_t::null:
            return "null";
        case Json::value_t::boolean:
            return std::string("the boolean ") + (value.get<bool>() ? "true" : "false");
        case Json::value_t::number_integer:
        case Json::value_t::number_unsigned:
        case Json::value_t::number_float:
            return "the number " + value.dump();
        case Json::value_t::string: {
            return "the string " + quotedExcerpt(value.get_ref<const std::string&>());
        }
        case Json::value_t::array: {
            const std::size_t n = value.size();
            return "an array of " + std::to_string(n) + (n == 1 ? " element" : " elements");
        }
        case Json::value_t::object:
            return "an object";
        case Json::value_t::binary:
        case Json::value_t::discarded:
            break;
    }
    return "a non-JSON value";
}

std::string quotedList(const std::vector<std::string>& names) {
    std::string list;
    for (const auto& name : names) {
        if (!list.empty()) list += ", ";
        list += quotedExcerpt(name);
    }
    return list;
}

float readFloat(const Json& value, const Location& where) {
    if (!value.is_number()) where.fail("expected a number, found " + describeValue(value));
    const double number = value.get<double>();
    if (const std::optional<float> rounded = floatOfNumber(number)) return *rounded;
    if (!(std::fabs(number) <= FLT_MAX)) {
        where.fail("number " + value.dump() +
                   " is outside the range of a 32-bit float (magnitude at most about 3.4e38)");
    }
    where.fail("number " + value.dump() +
               " underflows a 32-bit float (nonzero magnitude at least about 1.4e-45); write 0 or a larger value");
}

vec3 readVec3(const Json& value, const Location& where) {
    if (!value.is_array() || value.size() != 3) {
        where.fail("expected an array of 3 numbers, found " + describeValue(value));
    }
    return {readFloat(value[0], where.index(0)), readFloat(value[1], where.index(1)),
            readFloat(value[2], where.index(2))};
}

color readColor(const Json& value, const Location& where) {
    const color c = readVec3(value, where);
    for (int i = 0; i < 3; ++i) {
        if (c[i] < 0.0f) {
            where.index(static_cast<std::size_t>(i))
                .fail("colour components must be >= 0, found " + value[static_cast<std::size_t>(i)].dump());
        }
    }
    return c;
}

int readInt(const Json& value, const Location& where, int min, int max) {
    if (!value.is_number()) where.fail("expected an integer, found " + describeValue(value));
    // As a double every int is exact and every larger value still compares as
    // larger, so one comparison checks the range for int64, uint64 and float JSON numbers.
    const double number = value.get<double>();
    if (number != std::floor(number)) where.fail("expected an integer, found " + describeValue(value));
    if (number < min || number > max) {
        where.fail("expected an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "], found " +
                   value.dump());
    }
    return static_cast<int>(number);
}

bool readBool(const Json& value, const Location& where) {
    if (!value.is_boolean()) where.fail("expected true or false, found " + describeValue(value));
    return value.get<bool>();
}

std::string readString(const Json& value, const Location& where) {
    if (!value.is_string()) where.fail("expected a string, found " + describeValue(value));
    return value.get<std::string>();
}

void requireObject(const Json& value, const Location& where) {
    if (!value.is_object()) where.fail("expected an object, found " + describeValue(value));
}

void requireArray(const Json& value, const Location& where) {
    if (!value.is_array()) where.fail("expected an array, found " + describeValue(value));
}

ObjectReader::ObjectReader(const Json& object, Location where, std::initializer_list<std::string_view> allowedKeys)
    : object_(object), where_(std::move(where)) {
    if (allowedKeys.size() > kMaxKeys) throw BugError("ObjectReader: raise kMaxKeys");
    std::copy(allowedKeys.begin(), allowedKeys.end(), allowedKeyStore_.begin());
    allowedKeyCount_ = allowedKeys.size();
    const auto allowed = allowedKeyList();
    requireObject(object_, where_);
    for (const auto& [key, value] : object_.items()) {
        if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
        std::string message = "unknown key " + quotedExcerpt(key);
        if (const auto suggestion = closestMatch(key, allowed)) {
            message += "; did you mean " + Json(std::string(*suggestion)).dump() + "?";
        } else {
            message += "; expected one of " + quotedList({allowed.begin(), allowed.end()});
        }
        where_.fail(message);
    }
}

const Json* ObjectReader::find(std::string_view key) const {
    // Reading a key that is not declared allowed would make it unreachable
    // (construction rejects it), so this is a parser bug, caught by any test.
    if (std::ranges::find(allowedKeyList(), key) == allowedKeyList().end()) {
        throw BugError("scene parser reads undeclared key \"" + std::string(key) + "\" at " +
                       displayPath(where_.path()));
    }
    const auto it = object_.find(key);
    return it == object_.end() ? nullptr : &*it;
}

const Json& ObjectReader::require(std::string_view key) const {
    const Json* value = find(key);
    if (value == nullptr) where_.fail("missing required key " + Json(std::string(key)).dump());
    return *value;
}

void ObjectReader::read(std::string_view key, float& out) const {
    if (const Json* value = find(key)) out = readFloat(*value, at(key));
}
void ObjectReader::read(std::string_view key, vec3& out) const {
    if (const Json* value = find(key)) out = readVec3(*value, at(key));
}
void ObjectReader::read(std::string_view key, bool& out) const {
    if (const Json* value = find(key)) out = readBool(*value, at(key));
}
void ObjectReader::readColor(std::string_view key, color& out) const {
    if (const Json* value = find(key)) out = rt::readColor(*value, at(key));
}
void ObjectReader::readInt(std::string_view key, int& out, int min, int max) const {
    if (const Json* value = find(key)) out = rt::readInt(*value, at(key), min, max);
}

}  // namespace rt
