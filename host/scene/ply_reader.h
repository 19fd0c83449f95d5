// PLY meshes, ASCII and binary of either byte order, read in-process: the
// header parsed, the body checked against it row by row and decoded in the
// same walk, straight from the bytes the input layer read (no library's
// intermediate copy, no allocation per face). Header grammar and types:
// paulbourke.net/dataformats/ply. assimp 5.2 read PLY before; it walked a
// binary body as far as the header's counts said, past the end of a
// truncated file (a crash), and allocated every face apart (most of a 1 M
// triangle load, docs/bench/loading.md).
#pragma once

#include <string>
#include <string_view>

#include "mesh_module.h"
#include "scene_location.h"

namespace rt {

// The triangles of the PLY `bytes`: the vertex element's x, y, z (and nx,
// ny, nz, when it has all three) at the corners of each face's
// vertex_indices (or vertex_index) list, a polygon of n corners split into
// the fan of n - 2 triangles about its first corner. Other elements and
// properties are skipped. Throws SceneError naming `name` and the line
// (header, ASCII body) or the byte offset (binary body) where the file stops
// matching its header: an unknown type or format, an element whose rows run
// past the end of the file, an ASCII row with too few numbers or a token
// that is not one, a face of fewer than 3 corners or naming a vertex the
// file does not have (indices past 2^32 included).
MeshReadResult readPly(std::string_view bytes, const std::string& name, const Location& where);

}  // namespace rt
