// A large scene's "objects" array read straight from its text, on several
// threads. The text path of scene_loader.cpp (simdjson walking the whole
// document, one entry at a time) stays the reference: this reader only
// finds and reads the array, and gives up (nullopt) at the first thing it
// does not recognise, so that the caller reads the file the usual way and
// every message stays that path's.
//
// The array is cut into byte ranges, one per thread. A range past the first
// starts at its first "}" "," "{" (the '{'), a guess from the bytes alone; it
// is kept only if the range before it, read entry by entry from the array's
// first element, stops exactly there, so an entry is never read from the
// middle of another (or of a string).
#pragma once

#include <cstddef>
#include <optional>
#include <string_view>
#include <vector>

#include "plain_object_text.h"

namespace rt {

// Where `key`'s value begins (its first byte) when `text` is a JSON object
// whose members before that key are read without surprise (a key with an
// escape, an unclosed value: nullopt).
std::optional<std::size_t> findTopLevelValue(std::string_view text, std::string_view key);

// One value's extent from its first byte, by brackets and strings only (no
// other syntax is checked): its length and how deeply it nests (0 for a
// scalar), or nullopt when it does not end before the text does.
struct ValueExtent {
    std::size_t length = 0;
    std::size_t depth = 0;
};
std::optional<ValueExtent> valueExtent(std::string_view text);

// The entries of the array whose '[' is text[open], range by range: each either
// read as a plain object (plain_object_text.h) or left whole, as its
// extent, for the caller to parse as a tree.
struct ObjectArrayText {
    struct Entry {
        std::size_t offset = 0;            // its first byte in the text
        std::optional<PlainObject> plain;  // when it is plain
        ValueExtent extent;                // when it is not
    };
    std::vector<std::vector<Entry>> ranges;  // the entries of each range, in order
    std::size_t close = 0;                   // the offset of the array's ']'
};

// nullopt when the array does not read as entries separated by commas
// (whitespace around them allowed) up to its ']', or when a range's guess
// was wrong. `threads` ranges at most, none shorter than `minRangeBytes`.
std::optional<ObjectArrayText> readObjectArrayText(std::string_view text, std::size_t open, unsigned threads,
                                                   std::size_t minRangeBytes);

}  // namespace rt
