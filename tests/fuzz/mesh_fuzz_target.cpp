// libFuzzer entry point over the mesh reader module (appendLibraryMesh:
// assimp, the in-process PLY reader, the content and range checks). The first
// byte picks the extension (so the reader) and "smooth"; the rest is the file.
#include <array>

#include "fuzz_mesh_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static constexpr std::array<const char*, 4> kNames{"fuzz.ply", "fuzz.stl", "fuzz.gltf", "fuzz.glb"};
    if (size == 0) return 0;
    rt::fuzz::loadMeshFile(data + 1, size - 1, kNames[data[0] % kNames.size()], (data[0] & 4) != 0);
    return 0;
}
