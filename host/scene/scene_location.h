// Where a value sits in a scene file: the file's display name plus a JSON path
// such as objects[2].radius. Every SceneError and warning is built from one, so
// all messages share the "<file>: <where>: <message>" shape.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <utility>

namespace rt {

class Location {
public:
    // The file itself; its path is empty and prints as "top level".
    explicit Location(const std::string& file) : file_(&file) {}

    Location key(std::string_view key) const;
    Location index(std::size_t index) const;

    const std::string& path() const { return path_; }

    // "<file>: <where>: <message>"
    std::string describe(std::string_view message) const;
    [[noreturn]] void fail(std::string_view message) const;

private:
    Location(const std::string* file, std::string path) : file_(file), path_(std::move(path)) {}

    const std::string* file_;  // owned by the caller; outlives every Location made from it
    std::string path_;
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
