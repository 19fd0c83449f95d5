// Whole-file reads of scene and mesh text that cannot run forever: devices and
// directories are refused before reading, every input is capped at a size
// limit, and a NUL byte (never part of JSON or OBJ text) stops the read at the
// chunk that holds it, so an endless stream of zeros fails at once.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace rt {

// The input size limit when $RAYTRACE_MAX_INPUT_BYTES is unset: above the
// 89-165 MB of a 1 M-sphere scene and the ~400 MB of a 10 M-triangle OBJ.
constexpr std::uint64_t kDefaultMaxInputBytes = std::uint64_t(4) << 30;
constexpr const char* kMaxInputBytesVariable = "RAYTRACE_MAX_INPUT_BYTES";

// What an input is, for messages: {"scene file", "a scene file (.json)"}.
struct InputKind {
    std::string_view name;
    std::string_view expected;
};

struct TextInput {
    std::string text;                    // the bytes read; capacity >= size + the padding asked for
    std::optional<std::size_t> nulByte;  // offset of a NUL byte in text (the read stopped there)
};

// Reads `path` ("-" is standard input) whole, up to the limit set by
// $RAYTRACE_MAX_INPUT_BYTES (default kDefaultMaxInputBytes). `padding` spare
// bytes of capacity follow the text (a SIMD parser reads past the end).
// Throws SceneError "<shownAs>: <why it was refused>": shownAs names the input
// as the caller's messages do (the scene file, or the mesh's place in it).
TextInput readTextInput(const std::filesystem::path& path, const InputKind& kind, const std::string& shownAs,
                        std::size_t padding = 0);

// readTextInput for a binary file (a binary PLY or STL, a glTF buffer): the
// same refusals and limit, but NUL bytes are data.
std::string readBinaryInput(const std::filesystem::path& path, const InputKind& kind, const std::string& shownAs);

}  // namespace rt
