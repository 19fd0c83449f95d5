#include "obj_text.h"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <span>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace rt {
namespace {

bool isObjSpace(char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

// One line's tokens, split at OBJ whitespace.
struct Tokens {
    std::string_view rest;

    std::string_view next() {
        std::size_t first = 0;
        while (first < rest.size() && isObjSpace(rest[first])) ++first;
        std::size_t last = first;
        while (last < rest.size() && !isObjSpace(rest[last])) ++last;
        const std::string_view token = rest.substr(first, last - first);
        rest.remove_prefix(last);
        return token;
    }
    std::string_view trimmedRest() const {
        std::string_view r = rest;
        while (!r.empty() && isObjSpace(r.front())) r.remove_prefix(1);
        while (!r.empty() && isObjSpace(r.back())) r.remove_suffix(1);
        return r;
    }
};

// Calls visit(lineNumber, tokens-after-the-tag, tag) for each line.
template <class Visit>
void forEachLine(std::string_view text, Visit&& visit) {
    std::size_t lineNo = 1;
    for (std::size_t start = 0; start < text.size(); ++lineNo) {
        const void* newline = std::memchr(text.data() + start, '\n', text.size() - start);
        const std::size_t end = newline ? std::size_t(static_cast<const char*>(newline) - text.data()) : text.size();
        Tokens tokens{text.substr(start, end - start)};
        start = end + 1;
        const std::string_view tag = tokens.next();
        visit(lineNo, tokens, tag);
    }
}

// v, vt and vn lines: the lists face indices point into.
struct ObjCounts {
    std::int64_t vertices = 0, texcoords = 0, normals = 0, faces = 0;
};

struct ObjElement {
    std::string_view one, many;  // "vertex", "vertices"
};

// A face corner's index, 0-based, or the reason it is not one. OBJ indices
// are 1-based, and negative ones count back from the last element defined
// so far. The message is built only for an index that fails: at a million
// faces, building it for each (quotedExcerpt escapes through a JSON string)
// cost more than the whole parse.
std::int64_t resolveObjIndex(std::string_view text, std::int64_t definedSoFar, std::int64_t total,
                             const ObjElement& what, std::string& problem) {
    std::int64_t index = 0;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), index);
    const bool whole = !text.empty() && error != std::errc::invalid_argument && end == text.data() + text.size();
    const bool inRange = error != std::errc::result_out_of_range && index != 0 && index <= total;
    if (whole && inRange && index >= -definedSoFar) return index > 0 ? index - 1 : definedSoFar + index;
    const std::string shown = std::string(what.one) + " index " + quotedExcerpt(text);
    auto count = [&](std::int64_t n) { return std::to_string(n) + " " + std::string(n == 1 ? what.one : what.many); };
    if (!whole) problem = shown + " is not a whole number";
    else if (!inRange) problem = shown + " is out of range: the file has " + count(total) + ", numbered from 1";
    else problem = shown + " is out of range: counting back, only " + count(definedSoFar) + " come before it";
    return -1;
}

// An OBJ number as a finite float: the whole token a decimal (a leading '+'
// allowed, as tinyobjloader allows it), finite and within float range.
std::optional<float> finiteObjNumber(std::string_view token) {
    if (token.size() > 1 && token[0] == '+' && token[1] != '-') token.remove_prefix(1);
    double value = 0;
    const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (error != std::errc() || end != token.data() + token.size() || !std::isfinite(value) ||
        std::abs(value) > double(std::numeric_limits<float>::max()))
        return std::nullopt;
    return float(value);
}

// Ear clipping costs up to O(n^3) for a polygon of n corners; a concave one
// larger than this (rare in real files, easy to write in a hostile one) is
// split as a fan instead. A convex polygon of any size is a fan, which covers
// it exactly.
constexpr std::size_t kMaxEarClippedCorners = 64;

// Triangles of one face, appended to `out` in the corners' order.
class Triangulator {
public:
    explicit Triangulator(const std::vector<float>& vertices) : vertices_(vertices) {}

    void split(std::span<const ObjCorner> face, std::vector<ObjCorner>& out) {
        const std::size_t n = face.size();
        auto emit = [&](std::size_t a, std::size_t b, std::size_t c) { out.insert(out.end(), {face[a], face[b], face[c]}); };
        if (n == 3) return emit(0, 1, 2);
        if (n == 4) {
            // The shorter diagonal, in float, as tinyobjloader chooses it.
            const glm::vec3 e02 = at(face[2]) - at(face[0]), e13 = at(face[3]) - at(face[1]);
            if (glm::dot(e02, e02) < glm::dot(e13, e13)) {
                emit(0, 1, 2);
                emit(0, 2, 3);
            } else {
                emit(0, 1, 3);
                emit(1, 2, 3);
            }
            return;
        }
        remaining_.resize(n);
        for (std::size_t i = 0; i < n; ++i) remaining_[i] = i;
        clipEars(face, emit);
        for (std::size_t k = 1; k + 1 < remaining_.size(); ++k) emit(remaining_[0], remaining_[k], remaining_[k + 1]);
    }

private:
    glm::vec3 at(ObjCorner c) const { return {vertices_[3 * c.vertex], vertices_[3 * c.vertex + 1], vertices_[3 * c.vertex + 2]}; }

    // Ear clipping (Eberly, "Triangulation by Ear Clipping", 2002) in the
    // plane across the largest component of the Newell normal (Sutherland,
    // Sproull and Schumacker 1974); leaves in remaining_ what it could not
    // clip (a degenerate rest), which split() fans.
    template <class Emit>
    void clipEars(std::span<const ObjCorner> face, Emit& emit) {
        const std::size_t n = face.size();
        glm::vec3 normal(0.0f);
        for (std::size_t i = 0; i < n; ++i) {
            const glm::vec3 p = at(face[i]), q = at(face[(i + 1) % n]);
            normal += glm::vec3((p.y - q.y) * (p.z + q.z), (p.z - q.z) * (p.x + q.x), (p.x - q.x) * (p.y + q.y));
        }
        const glm::vec3 size = glm::abs(normal);
        const int drop = size.x >= size.y && size.x >= size.z ? 0 : (size.y >= size.z ? 1 : 2);
        const float orientation = normal[drop] >= 0.0f ? 1.0f : -1.0f;
        points_.resize(n);
        for (std::size_t i = 0; i < n; ++i) {
            const glm::vec3 p = at(face[i]);
            points_[i] = {p[(drop + 1) % 3], p[(drop + 2) % 3]};
        }
        auto turn = [&](std::size_t a, std::size_t b, std::size_t c) {
            const glm::vec2 u = points_[b] - points_[a], v = points_[c] - points_[b];
            return orientation * (u.x * v.y - u.y * v.x);
        };
        bool convex = true;
        for (std::size_t i = 0; i < n && convex; ++i) convex = turn(i, (i + 1) % n, (i + 2) % n) >= 0.0f;
        if (convex || n > kMaxEarClippedCorners) return;  // the fan split() makes of what remains
        while (remaining_.size() > 3) {
            const std::size_t m = remaining_.size();
            bool clipped = false;
            for (std::size_t i = 0; i < m && !clipped; ++i) {
                const std::size_t a = remaining_[(i + m - 1) % m], b = remaining_[i], c = remaining_[(i + 1) % m];
                if (turn(a, b, c) <= 0.0f) continue;  // reflex or straight: not an ear
                bool empty = true;
                for (std::size_t j = 0; j < m && empty; ++j) {
                    const std::size_t p = remaining_[j];
                    if (p == a || p == b || p == c || points_[p] == points_[a] || points_[p] == points_[b] ||
                        points_[p] == points_[c])
                        continue;
                    empty = !(turn(a, b, p) >= 0.0f && turn(b, c, p) >= 0.0f && turn(c, a, p) >= 0.0f);
                }
                if (!empty) continue;
                emit(a, b, c);
                remaining_.erase(remaining_.begin() + std::ptrdiff_t(i));
                clipped = true;
            }
            if (!clipped) return;
        }
    }

    const std::vector<float>& vertices_;
    std::vector<std::size_t> remaining_;
    std::vector<glm::vec2> points_;
};

}  // namespace

ObjText parseObjText(std::string_view text, const std::string& name, const Location& where, bool smooth,
                     const ObjMaterialHooks& hooks) {
    auto fail = [&](std::size_t lineNo, const std::string& message) {
        where.fail(name + ":" + std::to_string(lineNo) + ": " + message);
    };
    // One pass. A positive index may name an element defined later in the
    // file, so one past the elements read so far is pending until the whole
    // file's count is known: at the end, or, before any other error (or
    // usemtl and mtllib, whose own errors may end the read), from a count
    // of the whole text, so that the first error in the file is the one
    // reported, as a count before the parse would have had it.
    struct Pending {
        std::size_t line;
        std::string_view token;
        int kind;  // 0 vertex, 1 texture coordinate, 2 normal
        std::int64_t index;
    };
    static const ObjElement kElements[3] = {
        {"vertex", "vertices"}, {"texture coordinate", "texture coordinates"}, {"normal", "normals"}};
    std::vector<Pending> pending;
    std::size_t pendingChecked = 0;
    std::optional<ObjCounts> wholeFile;
    auto checkPending = [&](const ObjCounts& total) {
        for (; pendingChecked < pending.size(); ++pendingChecked) {
            const Pending& p = pending[pendingChecked];
            const std::int64_t all = p.kind == 0 ? total.vertices : p.kind == 1 ? total.texcoords : total.normals;
            if (p.index <= all) continue;
            std::string problem;
            resolveObjIndex(p.token, all, all, kElements[p.kind], problem);
            fail(p.line, problem);
        }
    };
    auto wholeFileCounts = [&]() -> const ObjCounts& {
        if (!wholeFile) {
            ObjCounts count;
            forEachLine(text, [&](std::size_t, Tokens&, std::string_view tag) {
                count.vertices += tag == "v";
                count.texcoords += tag == "vt";
                count.normals += tag == "vn";
            });
            wholeFile = count;
        }
        return *wholeFile;
    };
    auto settlePending = [&] {
        if (pendingChecked < pending.size()) checkPending(wholeFileCounts());
    };
    auto failHere = [&](std::size_t lineNo, const std::string& message) {
        settlePending();
        fail(lineNo, message);
    };
    ObjText out;
    int32_t material = -1;
    ObjCounts sofar;
    // Triangulation needs every vertex a face names, which a positive index
    // may define later: faces are kept as corners until the end.
    std::vector<ObjCorner> faceCorners;
    std::vector<std::size_t> faceStart;  // per face: its first corner in faceCorners
    std::vector<int32_t> faceMaterial;
    forEachLine(text, [&](std::size_t lineNo, Tokens& tokens, std::string_view tag) {
        if (tag == "v" || tag == "vn") {
            std::vector<float>& list = tag == "v" ? out.vertices : out.normals;
            int read = 0;
            for (std::string_view token = tokens.next(); !token.empty(); token = tokens.next(), ++read) {
                const std::optional<float> value = finiteObjNumber(token);
                if (!value)
                    failHere(lineNo, std::string(tag == "v" ? "vertex" : "normal") + " coordinate " +
                                         quotedExcerpt(token) + " is not a finite number");
                if (read < 3) list.push_back(*value);  // a 4th (w) or colour r g b follow, unused
            }
            for (; read < 3; ++read) list.push_back(0.0f);  // missing coordinates read as 0, as tinyobjloader reads them
            (tag == "v" ? sofar.vertices : sofar.normals) += 1;
        } else if (tag == "vt") {
            ++sofar.texcoords;
        } else if (tag == "f") {
            std::size_t corners = 0;
            faceStart.push_back(faceCorners.size());
            faceMaterial.push_back(material);
            for (std::string_view corner = tokens.next(); !corner.empty(); corner = tokens.next(), ++corners) {
                // v, v/vt, v//vn or v/vt/vn
                const std::size_t slash = corner.find('/');
                const std::size_t second = slash == std::string_view::npos ? slash : corner.find('/', slash + 1);
                std::string problem;
                auto resolve = [&](std::string_view index, std::int64_t definedSoFar, int kind) {
                    // Any positive index is in range until the file's count says otherwise.
                    const std::int64_t resolved = resolveObjIndex(
                        index, definedSoFar, std::numeric_limits<std::int64_t>::max(), kElements[kind], problem);
                    if (!problem.empty()) {
                        // Refused whatever the count: the message names the file's own count.
                        settlePending();
                        const ObjCounts& all = wholeFileCounts();
                        problem.clear();
                        resolveObjIndex(index, definedSoFar,
                                        kind == 0 ? all.vertices : kind == 1 ? all.texcoords : all.normals,
                                        kElements[kind], problem);
                        fail(lineNo, problem);
                    }
                    if (resolved >= definedSoFar) pending.push_back({lineNo, index, kind, resolved + 1});
                    return resolved;
                };
                ObjCorner c;
                c.vertex = uint32_t(resolve(corner.substr(0, slash), sofar.vertices, 0));
                if (slash != std::string_view::npos) {
                    const std::string_view texcoord = corner.substr(slash + 1, second - slash - 1);
                    if (!texcoord.empty() || second == std::string_view::npos) resolve(texcoord, sofar.texcoords, 1);
                }
                if (second != std::string_view::npos) {
                    c.normal = int32_t(resolve(corner.substr(second + 1), sofar.normals, 2));
                } else if (smooth) {
                    failHere(lineNo, "\"smooth\": true needs a vertex normal (vn) at every corner; corner " +
                                         quotedExcerpt(corner) + " has none");
                }
                faceCorners.push_back(c);
            }
            if (corners < 3) failHere(lineNo, "a face needs at least 3 corners, found " + std::to_string(corners));
        } else if (tag == "usemtl") {
            settlePending();
            material = hooks.use(tokens.next());
        } else if (tag == "mtllib") {
            settlePending();
            if (tokens.trimmedRest().empty()) fail(lineNo, "mtllib names no file");
            hooks.library(tokens.trimmedRest());
        }
    });
    checkPending(sofar);  // the whole file's counts now
    if (sofar.vertices > std::numeric_limits<int32_t>::max() || sofar.normals > std::numeric_limits<int32_t>::max())
        where.fail(name + ": more vertices or normals than a mesh holds (2^31)");
    out.corners.reserve(faceCorners.size());
    out.material.reserve(faceStart.size());
    Triangulator triangulator(out.vertices);
    faceStart.push_back(faceCorners.size());
    for (std::size_t f = 0; f + 1 < faceStart.size(); ++f) {
        const std::size_t before = out.corners.size();
        triangulator.split({faceCorners.data() + faceStart[f], faceStart[f + 1] - faceStart[f]}, out.corners);
        out.material.insert(out.material.end(), (out.corners.size() - before) / 3, faceMaterial[f]);
    }
    return out;
}

}  // namespace rt
