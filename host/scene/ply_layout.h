// A PLY file's layout checked before assimp reads it: assimp 5.2 walks a
// binary body as far as the header's counts say, past the end of a truncated
// file or one whose counts lie (a crash, not an error). Header grammar and
// types: paulbourke.net/dataformats/ply.
#pragma once

#include <string>
#include <string_view>

#include "scene_location.h"

namespace rt {

// Throws SceneError naming `name` and the line (header, ASCII body) or the
// byte offset (binary body) where the file stops matching its header: an
// unknown type or format, an element whose rows run past the end of the
// file, an ASCII row with too few numbers.
void requirePlyLayout(std::string_view bytes, const std::string& name, const Location& where);

}  // namespace rt
