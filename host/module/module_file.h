// The project's dlopen'ed modules (the image writer raytrace-image.so, the mesh
// reader raytrace-mesh.so): each keeps a library with hundreds of dependencies
// out of every process that does not need it. One way to find and open them.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace rt {

// Where a module may be, in order: beside the executable (the build tree),
// then ../lib/raytrace/ from it (an installed prefix). Found through
// /proc/self/exe, so the binary runs from any directory; empty when that is
// unreadable.
std::vector<std::filesystem::path> moduleCandidates(const std::string& fileName);

struct OpenedModule {
    std::filesystem::path path;
    const void* api = nullptr;  // what the entry point returned; its first member is its uint32_t version
    std::string error;          // why not, naming the file, when api is null
};

// Opens the first candidate that exists (never unloaded) and calls its C entry
// point `entry`, a `const void* ()` returning the module's API struct. `what` names the
// module in messages ("image writer module"). Fails, with the reason in
// error, when none exists, dlopen refuses it, or the entry point is missing or
// of another version.
OpenedModule openModule(const std::string& fileName, const std::string& what, const char* entry, uint32_t version);

}  // namespace rt
