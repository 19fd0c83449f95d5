#include "mesh_format.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cstring>

namespace rt {
namespace {

struct FormatName {
    MeshFormat format;
    std::string_view extension;
    std::string_view name;
};
constexpr std::array<FormatName, 5> kFormats{{
    {MeshFormat::Obj, ".obj", "an OBJ file"},
    {MeshFormat::Ply, ".ply", "a PLY file"},
    {MeshFormat::Stl, ".stl", "an STL file"},
    {MeshFormat::Gltf, ".gltf", "a glTF JSON file"},
    {MeshFormat::Glb, ".glb", "a binary glTF file"},
}};

const FormatName& nameOf(MeshFormat format) {
    return *std::find_if(kFormats.begin(), kFormats.end(), [&](const FormatName& f) { return f.format == format; });
}

std::string_view afterSpace(std::string_view bytes) {
    std::size_t first = 0;
    while (first < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[first]))) ++first;
    return bytes.substr(first);
}

bool startsWith(std::string_view bytes, std::string_view prefix) { return bytes.substr(0, prefix.size()) == prefix; }

// A binary STL: an 80-byte header, a little-endian facet count, 50 bytes a facet.
bool isBinaryStl(std::string_view bytes) {
    if (bytes.size() < 84) return false;
    uint32_t facets = 0;
    for (int i = 3; i >= 0; --i) facets = facets << 8 | static_cast<unsigned char>(bytes[80 + std::size_t(i)]);
    return bytes.size() == 84 + 50 * uint64_t(facets);
}

}  // namespace

std::string describeMeshFormat(MeshFormat format) {
    const FormatName& f = nameOf(format);
    return std::string(f.name) + " (" + std::string(f.extension) + ")";
}

std::optional<MeshFormat> meshFormatOfExtension(const std::filesystem::path& path) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    for (const FormatName& f : kFormats)
        if (ext == f.extension) return f.format;
    return std::nullopt;
}

std::optional<MeshFormat> meshFormatOfContent(std::string_view bytes) {
    if (startsWith(bytes, "ply\n") || startsWith(bytes, "ply\r\n")) return MeshFormat::Ply;
    if (startsWith(bytes, "glTF")) return MeshFormat::Glb;
    // Before "solid": many binary STL writers begin their header with it.
    if (isBinaryStl(bytes)) return MeshFormat::Stl;
    const std::string_view text = afterSpace(bytes);
    if (startsWith(text, "solid") && text.find("facet") != std::string_view::npos) return MeshFormat::Stl;
    if (startsWith(text, "{")) return MeshFormat::Gltf;
    return std::nullopt;
}

bool isTextMesh(MeshFormat format, std::string_view bytes) {
    switch (format) {
    case MeshFormat::Obj:
    case MeshFormat::Gltf: return true;
    case MeshFormat::Ply: {
        const std::size_t line = bytes.substr(0, bytes.find("\nend_header")).find("\nformat ");
        return line != std::string_view::npos && startsWith(bytes.substr(line + 1), "format ascii");
    }
    case MeshFormat::Stl: return !isBinaryStl(bytes);
    case MeshFormat::Glb: break;
    }
    return false;
}

}  // namespace rt
