// libFuzzer entry point over the OBJ mesh path (appendObjMesh: the OBJ parser
// obj_text.cpp with its index and finiteness checks, .mtl files); "smooth"
// exercises the normals path. Each input is also parsed by obj_text's two
// passes, the whole file's and the ranges' (3 ranges, cut as short as a
// line), which must give the same mesh bit for bit and the same hook calls,
// or the same message.
#include <bit>
#include <optional>
#include <string>
#include <vector>

#include "fuzz_mesh_file.h"
#include "obj_text.h"

namespace {

struct Read {
    std::optional<rt::ObjText> obj;
    std::string error;
    std::vector<std::string> calls;
};

Read parse(std::string_view text, bool smooth, const rt::ObjReadOptions& options) {
    Read read;
    int32_t next = 0;
    const rt::ObjMaterialHooks hooks{[&](std::string_view files) { read.calls.push_back("library " + std::string(files)); },
                                     [&](std::string_view name) {
                                         read.calls.push_back("use " + std::string(name));
                                         return next++;
                                     }};
    const std::string file = "fuzz.json";
    try {
        read.obj = rt::parseObjText(text, "fuzz.obj", rt::Location(file), smooth, hooks, options);
    } catch (const rt::SceneError& error) {
        read.error = error.what();
    }
    return read;
}

bool same(const std::vector<float>& a, const std::vector<float>& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
        if (std::bit_cast<uint32_t>(a[i]) != std::bit_cast<uint32_t>(b[i])) return false;
    return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    rt::fuzz::loadMeshFile(data, size, "fuzz.obj", true);
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    const bool smooth = size % 2 == 0;
    const Read whole = parse(text, smooth, {1, 1});
    const Read ranges = parse(text, smooth, {3, 1});
    if (whole.error != ranges.error || whole.calls != ranges.calls || bool(whole.obj) != bool(ranges.obj))
        __builtin_trap();
    if (whole.obj) {
        const rt::ObjText &a = *whole.obj, &b = *ranges.obj;
        if (!same(a.vertices, b.vertices) || !same(a.normals, b.normals) || a.material != b.material ||
            a.corners.size() != b.corners.size())
            __builtin_trap();
        for (std::size_t i = 0; i < a.corners.size(); ++i)
            if (a.corners[i].vertex != b.corners[i].vertex || a.corners[i].normal != b.corners[i].normal) __builtin_trap();
    }
    return 0;
}
