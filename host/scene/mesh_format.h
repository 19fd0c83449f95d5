// Which mesh format a file is: by its extension (what chooses the reader) and
// by its first bytes (what it really is), so that a file whose content does
// not match its name is refused with both named instead of misread.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace rt {

enum class MeshFormat : uint32_t { Obj, Ply, Stl, Gltf, Glb };

// "an OBJ file (.obj)", for messages.
std::string describeMeshFormat(MeshFormat format);

// The format an extension names (any letter case), or none.
std::optional<MeshFormat> meshFormatOfExtension(const std::filesystem::path& path);

// What the bytes look like: PLY's "ply" line, glb's "glTF" magic, a binary
// STL's size (84 + 50 x its facet count), ASCII STL's "solid", JSON's "{"
// (a .gltf). OBJ has no signature: text that is none of these gives none.
std::optional<MeshFormat> meshFormatOfContent(std::string_view bytes);

// Whether `bytes`, in `format`, is text (so the NUL rule applies): OBJ, .gltf,
// ASCII PLY and ASCII STL.
bool isTextMesh(MeshFormat format, std::string_view bytes);

}  // namespace rt
