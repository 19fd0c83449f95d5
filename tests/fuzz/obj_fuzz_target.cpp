// libFuzzer entry point over the OBJ mesh path (appendObjMesh: the OBJ parser
// obj_text.cpp with its index and finiteness checks, .mtl files); "smooth" exercises the normals path.
#include "fuzz_mesh_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    rt::fuzz::loadMeshFile(data, size, "fuzz.obj", true);
    return 0;
}
