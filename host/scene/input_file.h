// Whole-file reads of scene and mesh text that cannot run forever: devices and
// directories are refused before reading, every input is capped at a size
// limit, and a NUL byte (never part of JSON or OBJ text) stops the read at the
// chunk that holds it, so an endless stream of zeros, or a sparse file of
// gigabytes, fails at once.
//
// And reads that stay where a scene may read: a file a scene refers to (a
// mesh, a mesh's material file or buffer) is opened only through
// openSceneInput, which allows it only under the scene's own folder or a
// folder widened by --allow-read / $RAYTRACE_ALLOW_READ, symlinks resolved
// first. Anything else is refused before a byte of it is read.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace rt {

// The input size limit when $RAYTRACE_MAX_INPUT_BYTES is unset: above the
// 89-165 MB of a 1 M-sphere scene and the ~400 MB of a 10 M-triangle OBJ.
constexpr std::uint64_t kDefaultMaxInputBytes = std::uint64_t(4) << 30;
constexpr const char* kMaxInputBytesVariable = "RAYTRACE_MAX_INPUT_BYTES";

constexpr const char* kAllowReadVariable = "RAYTRACE_ALLOW_READ";

// What an input is, for messages: {"scene file", "a scene file (.json)"}.
// A file a scene refers to is read only where the scene may read; the scene
// file itself, named by the person running the program, is not.
struct InputKind {
    std::string_view name;
    std::string_view expected;
    bool referencedByScene = false;
};

// The folders, besides its own, that every scene in this process may read
// under: --allow-read's, each named as `option` ("--allow-read DIR") in
// messages, then $RAYTRACE_ALLOW_READ's (a colon-separated list). Throws
// InputError for a folder that does not exist. Call once, before loading.
void allowReadsUnder(const std::vector<std::filesystem::path>& folders);

// While one exists (on this thread), files the scene refers to may be read
// under `sceneFolder` (for a scene on standard input, the working directory).
// The scene loader makes one around each parse.
class SceneReadScope {
public:
    explicit SceneReadScope(const std::filesystem::path& sceneFolder);
    ~SceneReadScope();
    SceneReadScope(const SceneReadScope&) = delete;
    SceneReadScope& operator=(const SceneReadScope&) = delete;

private:
    std::vector<std::filesystem::path> previous_;
};

// A regular file opened through openSceneInput on this thread, and how
// messages name it ("mesh file scene.json: objects[0].file: m.obj"): what an
// output must not overwrite.
struct OpenedInput {
    std::uint64_t device = 0;
    std::uint64_t inode = 0;
    std::string shownAs;
};

// The inputs opened on this thread since the last call, handed over once.
std::vector<OpenedInput> takeOpenedInputs();
// How many are recorded so far, and forgetting those after the first `count`
// (a read that is abandoned and done again).
std::size_t openedInputCount();
void forgetOpenedInputsAfter(std::size_t count);

// THE way to open an input for reading; every reader (and any library that
// opens files itself, through its I/O hooks) goes through it. Refuses, with
// SceneError "<shownAs>: <why>", a path outside the allowed folders when
// kind.referencedByScene (after resolving symlinks; the message names the
// path and --allow-read), a missing file, a directory or device. Returns an
// open read-only descriptor, which the caller closes.
int openSceneInput(const std::filesystem::path& path, const InputKind& kind, const std::string& shownAs);

struct TextInput {
    std::string text;                    // the bytes read; capacity >= size + the padding asked for
    std::optional<std::size_t> nulByte;  // offset of a NUL byte in text (the read stopped there)
};

// Reads `path` ("-" is standard input; else opened by openSceneInput) whole, up to the limit set by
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
