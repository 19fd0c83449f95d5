// Wavefront OBJ text -> vertices, normals and triangles, by pointer scans
// of the text the input layer read (std::from_chars, no streams, no
// allocation per line): one over the whole file, or, for a large one, one per
// range of lines on threads of their own (below). It replaced tinyobjloader's parse (still used for
// .mtl files), whose stream per line and face vectors were most of a 1 M
// triangle load (docs/bench/loading.md), and the separate check pass that
// had to run before it because tinyobjloader reads indices with atoi.
// Grammar: the OBJ appendix of the Wavefront Advanced Visualizer manual
// (paulbourke.net/dataformats/obj); of it, v, vn, vt, f, usemtl and mtllib
// are read, the rest (o, g, s, l, p, free-form geometry) is skipped.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "scene_location.h"

namespace rt {

struct ObjCorner {
    uint32_t vertex = 0;
    int32_t normal = -1;  // -1: the corner has none
};

struct ObjText {
    std::vector<float> vertices;     // x y z per v line
    std::vector<float> normals;      // x y z per vn line
    std::vector<ObjCorner> corners;  // 3 per triangle
    std::vector<int32_t> material;   // per triangle: what useMaterial returned for its usemtl, -1 before any
};

// What the parser asks of the mesh loader, in file order: a usemtl line's
// name becomes the material id of the faces after it (the names the
// mtllib lines before it defined), an mtllib line's file names are read.
struct ObjMaterialHooks {
    std::function<void(std::string_view files)> library;  // the rest of an mtllib line
    std::function<int32_t(std::string_view name)> use;    // a usemtl line's name -> id (-1: none)
};

// Throws SceneError naming `name` and the line: a v or vn coordinate that is
// not a finite float, a face of fewer than 3 corners, a corner index that is
// not a whole number or names an element the file does not have (1-based;
// negative counts back from the last one defined before the face; indices
// past 2^32 refused), and, with `smooth`, a corner without a normal index.
// A polygon of n corners becomes n - 2 triangles: a quad split along its
// shorter diagonal (as tinyobjloader splits it), a larger convex one as a
// fan, a concave one by ear clipping in the plane of its Newell normal (up
// to 64 corners; a fan beyond).
//
// A large file is read in ranges of whole lines, one per thread: a first
// pass counts each range's v, vt, vn and f lines, so that the second knows
// every index's range. At the first problem in any range (or none to be had)
// the whole file is read again in one pass, which gives the messages; both
// build the same mesh and make the same hook calls in the same order.
struct ObjReadOptions {
    unsigned threads = 0;                               // 0: one per core, at most 8
    std::size_t minRangeBytes = std::size_t(1) << 20;   // no range shorter (tests lower it)
};

ObjText parseObjText(std::string_view text, const std::string& name, const Location& where, bool smooth,
                     const ObjMaterialHooks& hooks, const ObjReadOptions& options = {});

// The ranges alone, `ranges` of them (or fewer: each ends at a newline);
// nullopt where they give up, before any hook call.
std::optional<ObjText> parseObjTextInRanges(std::string_view text, const std::string& name, const Location& where,
                                            bool smooth, const ObjMaterialHooks& hooks, std::size_t ranges);

}  // namespace rt
