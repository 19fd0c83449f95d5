// Where a value sits in a scene file: the file's display name plus a JSON path
// such as objects[2].radius. Every SceneError and warning is built from one, so
// all messages share the "<file>: <where>: <message>" shape.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <utility>

namespace rt {

//
// key() and index() cost no allocation: the Location they return refers to
// this one and to the key's text, and builds its path only for a message (a
// million objects made four path strings each, a tenth of their load). A
// copy or move builds the path, so a stored Location stands alone; one
// returned by key() or index() must not outlive this one or the key.
class Location {
public:
    // The file itself; its path is empty and prints as "top level".
    explicit Location(const std::string& file) : file_(&file) {}
    Location(const Location& other) : file_(other.file_), path_(other.path()) {}
    Location(Location&& other) : Location(static_cast<const Location&>(other)) {}
    Location& operator=(const Location& other) {
        if (this != &other) *this = Location(other);
        return *this;
    }
    Location& operator=(Location&& other) {
        file_ = other.file_;
        path_ = other.path();
        parent_ = nullptr;
        return *this;
    }

    Location key(std::string_view key) const { return Location(this, key, 0, false); }
    Location index(std::size_t index) const { return Location(this, {}, index, true); }

    std::string path() const;

    // "<file>: <where>: <message>"
    std::string describe(std::string_view message) const;
    [[noreturn]] void fail(std::string_view message) const;

private:
    Location(const Location* parent, std::string_view key, std::size_t index, bool isIndex)
        : file_(parent->file_), parent_(parent), key_(key), index_(index), isIndex_(isIndex) {}

    const std::string* file_;  // owned by the caller; outlives every Location made from it
    std::string path_;         // where parent_ is null: the whole path
    const Location* parent_ = nullptr;  // else: the parent's path, then this step
    std::string_view key_;
    std::size_t index_ = 0;
    bool isIndex_ = false;
};

// Appends a key the way paths print it: .name for plain names, ["..."] for the
// rest (material names may hold spaces or dots).
void appendKeyToPath(std::string& path, std::string_view key);

// Input text as a message quotes it: JSON-escaped, in double quotes, and
// for text longer than kExcerptBytes only its start, then the whole length:
// "aaaa..." (52428800 bytes). A message never echoes a long input whole.
constexpr std::size_t kExcerptBytes = 40;
std::string quotedExcerpt(std::string_view text);

// The <where> for a path: the path itself, or "top level" for the empty one.
std::string displayPath(std::string_view path);

// "<file>: <where>: <message>" for positions that are not a JSON path (line:column).
[[noreturn]] void failAt(const std::string& file, std::string_view where, std::string_view message);

}  // namespace rt
