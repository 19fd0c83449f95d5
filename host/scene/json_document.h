// Scene text -> JSON trees, with every syntax-level problem reported as
// "<file>: <line>:<column>: <message>". simdjson's On-Demand parser (Langdale &
// Lemire, "Parsing Gigabytes of JSON per Second", VLDB Journal 2019) finds the
// structure; the small trees the scene parsers read are built from it.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace rt {

// Spare bytes a caller should reserve after the text it parses; with fewer,
// parseJsonDocument copies the text once.
constexpr std::size_t kJsonReadPadding = 64;

// The deepest nesting of arrays and objects a scene may have (a scene needs 4:
// objects[i].center[j]); deeper text is an error, never a deep recursion.
constexpr std::size_t kMaxJsonNesting = 64;

// ordered_json keeps keys in file order, which is the order of Scene::materials.
using Json = nlohmann::ordered_json;

// Hands the elements of one top-level array over one at a time instead of
// keeping them all in the tree, so a million objects never exist as a DOM.
struct ArrayStream {
    std::string_view key;  // the top-level key whose array is streamed
    // Called when that array begins, with the top-level keys read so far;
    // returning false keeps the array in the tree as usual.
    std::function<bool(const Json& topLevelSoFar)> begin;
    std::function<void(Json element, std::size_t index)> element;
    // Optional, asked before each element's tree is built: the text from the
    // element's first byte to the end of the input. Returning true says it has
    // read the element itself, so its tree is never built; it may do so only
    // for an element it has checked to be well-formed JSON.
    std::function<bool(std::string_view elementText, std::size_t index)> text = nullptr;
};

// Accepts and skips one leading UTF-8 byte order mark. Rejects text that is not
// well-formed UTF-8 anywhere (not only inside strings), empty or blank text,
// JSON syntax errors, numbers that overflow a double (1e999) or underflow it to
// 0 (1e-999), nesting deeper than kMaxJsonNesting and duplicate keys in one
// object. Each number is its text's value correctly rounded to a double, and
// float(that double) is its text correctly rounded to a float. `capacity` is how many bytes may be read from text.data()
// (the parser reads up to 64 past the end; with less the text is copied).
// A streamed array is left in the tree as an empty array.
Json parseJsonDocument(std::string_view text, std::size_t capacity, const std::string& file,
                       const ArrayStream* stream = nullptr);

}  // namespace rt
