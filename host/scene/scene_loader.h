// JSON scene file (version 1) -> validated rt::Scene.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "error.h"
#include "input_file.h"
#include "scene.h"

namespace rt {

// A problem with the scene input. what() is "<file>: <where>: <message>", where
// <where> is a JSON path such as objects[2].radius or a line:column. Found
// before rendering, like every input problem.
class SceneError : public InputError {
public:
    using InputError::InputError;
};

// A material that both reflects and transmits doubles the rays at every
// level of the ray tree: 2^(max_depth + 1) - 1 rays per camera ray. Above
// this depth (131 071 rays) such a scene must bound the tree by weight instead.
constexpr int kMaxBranchingDepth = 16;

// Why the scene's ray tree is unbounded (max_depth above kMaxBranchingDepth
// with a reflecting and transmitting material and no min_weight), if it is.
std::optional<std::string> unboundedRayTree(const Scene& scene);

struct LoadedScene {
    Scene scene;
    std::vector<std::string> warnings;  // e.g. degenerate geometry; each names file and path
    std::vector<OpenedInput> inputs;    // every file read: the scene (unless stdin) and its meshes
};

// Reads and validates a scene file. path "-" reads standard input (display name "<stdin>").
LoadedScene loadSceneFile(const std::filesystem::path& path);

// How a large scene's "objects" array is read: straight from the text, on up
// to `threads` threads (0: one per core, at most 8), when the file has at
// least minBytes, each thread's range at least minRangeBytes
// (object_array_text.h); else, and wherever that reader gives up, by the
// path that walks the whole document. Both give the same scene and
// warnings; errors always come from the second. Tests lower the thresholds.
struct ObjectArrayOptions {
    std::size_t minBytes = std::size_t(1) << 20;
    unsigned threads = 0;
    std::size_t minRangeBytes = std::size_t(1) << 20;
};

// Parses scene text; displayName is used in messages, baseDir resolves relative paths.
LoadedScene parseScene(std::string_view text, const std::string& displayName, const std::filesystem::path& baseDir,
                       const ObjectArrayOptions& options = {});

}  // namespace rt
