// The mesh fuzz targets' one step: bytes -> a mesh file a fixed scene names
// -> parseScene (the mesh readers and their checks) -> packScene (BVH build
// over whatever triangles survive). rt::SceneError is the loaders' one way to
// reject input; any other exception, crash, sanitizer report, leak or hang
// is a bug.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

#include "gpu_scene.h"
#include "scene_loader.h"

namespace rt::fuzz {

// The loader reads meshes from files only, so each input is written to a
// per-process folder that the scene's folder is.
struct MeshDirectory {
    std::filesystem::path path =
        std::filesystem::temp_directory_path() / ("rt-mesh-fuzz-" + std::to_string(::getpid()));
    MeshDirectory() { std::filesystem::create_directories(path); }
    ~MeshDirectory() {
        std::error_code ignored;
        std::filesystem::remove_all(path, ignored);
    }
};

inline void loadMeshFile(const uint8_t* data, size_t size, const std::string& fileName, bool smooth) {
    static const MeshDirectory dir;
    {
        std::ofstream mesh(dir.path / fileName, std::ios::binary | std::ios::trunc);
        mesh.write(reinterpret_cast<const char*>(data), std::streamsize(size));
        if (!mesh) __builtin_trap();  // the harness itself failed, not the loader
    }
    const std::string scene = R"({
      "version": 1,
      "camera": {"eye": [0, 0, -5], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov_y_deg": 40},
      "render": {"width": 8, "height": 8},
      "lights": [{"type": "point", "position": [0, 5, -5], "intensity": [1, 1, 1]}],
      "materials": {"m": {"kd": [0.5, 0.5, 0.5]}},
      "objects": [{"type": "mesh", "file": ")" + fileName + R"(", "material": "m", "smooth": )" +
                              (smooth ? "true" : "false") + "}]}";
    try {
        rt::LoadedScene loaded = rt::parseScene(scene, "fuzz.json", dir.path);
        rt::GpuScene packed = rt::packScene(loaded.scene, rt::PackOptions{});
        // A mesh the loader accepted has at least one triangle.
        if (packed.triangles.empty()) __builtin_trap();
    } catch (const rt::SceneError&) {
    }
}

}  // namespace rt::fuzz
