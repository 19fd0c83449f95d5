#include "obj_text.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <limits>
#include <new>
#include <optional>
#include <span>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "worker_threads.h"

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

// What a pass over lines builds, before triangulation: for the whole file,
// or for one range of its lines (its counts then start from the elements
// defined before the range).
struct ObjLines {
    std::vector<float> vertices, normals;
    std::vector<ObjCorner> corners;      // of every face, in order
    std::vector<std::size_t> faceStart;  // per face: its first corner in `corners`
    std::vector<int32_t> faceMaterial;   // per face: `material` when it was read
    ObjCounts sofar;
    int32_t material = -1;
};

const ObjElement kElements[3] = {
    {"vertex", "vertices"}, {"texture coordinate", "texture coordinates"}, {"normal", "normals"}};

// One line, the same for both passes; the policy decides how a corner index
// is checked and what an error, usemtl and mtllib do:
//   fail(line, message), resolve(line, token, definedSoFar, kind) -> index,
//   use(line, name, lines), library(line, files).
template <class Policy>
void parseObjLine(std::size_t lineNo, Tokens& tokens, std::string_view tag, bool smooth, ObjLines& lines,
                  Policy& policy) {
    if (tag == "v" || tag == "vn") {
        std::vector<float>& list = tag == "v" ? lines.vertices : lines.normals;
        int read = 0;
        for (std::string_view token = tokens.next(); !token.empty(); token = tokens.next(), ++read) {
            const std::optional<float> value = finiteObjNumber(token);
            if (!value)
                policy.fail(lineNo, std::string(tag == "v" ? "vertex" : "normal") + " coordinate " +
                                        quotedExcerpt(token) + " is not a finite number");
            if (read < 3) list.push_back(*value);  // a 4th (w) or colour r g b follow, unused
        }
        for (; read < 3; ++read) list.push_back(0.0f);  // missing coordinates read as 0, as tinyobjloader reads them
        (tag == "v" ? lines.sofar.vertices : lines.sofar.normals) += 1;
    } else if (tag == "vt") {
        ++lines.sofar.texcoords;
    } else if (tag == "f") {
        std::size_t corners = 0;
        lines.faceStart.push_back(lines.corners.size());
        lines.faceMaterial.push_back(lines.material);
        for (std::string_view corner = tokens.next(); !corner.empty(); corner = tokens.next(), ++corners) {
            // v, v/vt, v//vn or v/vt/vn
            const std::size_t slash = corner.find('/');
            const std::size_t second = slash == std::string_view::npos ? slash : corner.find('/', slash + 1);
            ObjCorner c;
            c.vertex = uint32_t(policy.resolve(lineNo, corner.substr(0, slash), lines.sofar.vertices, 0));
            if (slash != std::string_view::npos) {
                const std::string_view texcoord = corner.substr(slash + 1, second - slash - 1);
                if (!texcoord.empty() || second == std::string_view::npos)
                    policy.resolve(lineNo, texcoord, lines.sofar.texcoords, 1);
            }
            if (second != std::string_view::npos) {
                c.normal = int32_t(policy.resolve(lineNo, corner.substr(second + 1), lines.sofar.normals, 2));
            } else if (smooth) {
                policy.fail(lineNo, "\"smooth\": true needs a vertex normal (vn) at every corner; corner " +
                                        quotedExcerpt(corner) + " has none");
            }
            lines.corners.push_back(c);
        }
        if (corners < 3) policy.fail(lineNo, "a face needs at least 3 corners, found " + std::to_string(corners));
    } else if (tag == "usemtl") {
        policy.use(lineNo, tokens.next(), lines);
    } else if (tag == "mtllib") {
        policy.library(lineNo, tokens.trimmedRest());
    }
}

std::int64_t countOf(const ObjCounts& counts, int kind) {
    return kind == 0 ? counts.vertices : kind == 1 ? counts.texcoords : counts.normals;
}

// The v, vt, vn and f lines of `text`.
ObjCounts countElements(std::string_view text) {
    ObjCounts count;
    forEachLine(text, [&](std::size_t, Tokens&, std::string_view tag) {
        count.vertices += tag == "v";
        count.texcoords += tag == "vt";
        count.normals += tag == "vn";
        count.faces += tag == "f";
    });
    return count;
}

// The pass over the whole file, whose messages are the reader's. A positive
// index may name an element defined later in the file, so one past the
// elements read so far is pending until the whole file's count is known: at
// the end, or, before any other error (or usemtl and mtllib, whose own errors
// may end the read), from a count of the whole text, so that the first error
// in the file is the one reported, as a count before the parse would have had it.
class WholeFilePass {
public:
    WholeFilePass(std::string_view text, const std::string& name, const Location& where, const ObjMaterialHooks& hooks)
        : text_(text), name_(name), where_(where), hooks_(hooks) {}

    [[noreturn]] void fail(std::size_t lineNo, const std::string& message) {
        settlePending();
        failNow(lineNo, message);
    }
    std::int64_t resolve(std::size_t lineNo, std::string_view index, std::int64_t definedSoFar, int kind) {
        // Any positive index is in range until the file's count says otherwise.
        std::string problem;
        const std::int64_t resolved =
            resolveObjIndex(index, definedSoFar, std::numeric_limits<std::int64_t>::max(), kElements[kind], problem);
        if (!problem.empty()) {
            // Refused whatever the count: the message names the file's own count.
            settlePending();
            problem.clear();
            resolveObjIndex(index, definedSoFar, countOf(wholeFileCounts(), kind), kElements[kind], problem);
            failNow(lineNo, problem);
        }
        if (resolved >= definedSoFar) pending_.push_back({lineNo, index, kind, resolved + 1});
        return resolved;
    }
    void use(std::size_t, std::string_view material, ObjLines& lines) {
        settlePending();
        lines.material = hooks_.use(material);
    }
    void library(std::size_t lineNo, std::string_view files) {
        settlePending();
        if (files.empty()) failNow(lineNo, "mtllib names no file");
        hooks_.library(files);
    }
    // At the end: the whole file's counts are the ones read.
    void finish(const ObjCounts& total) { checkPending(total); }

private:
    struct Pending {
        std::size_t line;
        std::string_view token;
        int kind;  // 0 vertex, 1 texture coordinate, 2 normal
        std::int64_t index;
    };

    [[noreturn]] void failNow(std::size_t lineNo, const std::string& message) {
        where_.fail(name_ + ":" + std::to_string(lineNo) + ": " + message);
    }
    void checkPending(const ObjCounts& total) {
        for (; pendingChecked_ < pending_.size(); ++pendingChecked_) {
            const Pending& p = pending_[pendingChecked_];
            const std::int64_t all = countOf(total, p.kind);
            if (p.index <= all) continue;
            std::string problem;
            resolveObjIndex(p.token, all, all, kElements[p.kind], problem);
            failNow(p.line, problem);
        }
    }
    const ObjCounts& wholeFileCounts() {
        if (!wholeFile_) wholeFile_ = countElements(text_);
        return *wholeFile_;
    }
    void settlePending() {
        if (pendingChecked_ < pending_.size()) checkPending(wholeFileCounts());
    }

    std::string_view text_;
    const std::string& name_;
    const Location& where_;
    const ObjMaterialHooks& hooks_;
    std::vector<Pending> pending_;
    std::size_t pendingChecked_ = 0;
    std::optional<ObjCounts> wholeFile_;
};

// The pass over one range of lines, on a thread of its own. It knows the
// counts before its range and in the whole file (from a first pass that
// counts them), so every index is checked as it is read. It has no
// messages: at any problem it gives up (GiveUp), and the whole file is read
// again by WholeFilePass, which reports it. usemtl and mtllib lines are
// kept, for the calls to replay in file order once every range is read;
// a face's material is meanwhile the index of its range's last usemtl (-1:
// the one in effect where the range starts).
struct GiveUp {};

struct MaterialLine {
    bool library = false;  // mtllib (else usemtl)
    std::string_view text;
};

class RangePass {
public:
    explicit RangePass(const ObjCounts& total) : total_(total) {}

    [[noreturn]] void fail(std::size_t, const std::string&) { throw GiveUp{}; }
    std::int64_t resolve(std::size_t, std::string_view index, std::int64_t definedSoFar, int kind) {
        std::string problem;
        const std::int64_t resolved = resolveObjIndex(index, definedSoFar, countOf(total_, kind), kElements[kind], problem);
        if (!problem.empty()) throw GiveUp{};
        return resolved;
    }
    void use(std::size_t, std::string_view material, ObjLines& lines) {
        lines.material = int32_t(materialLines.size());
        materialLines.push_back({false, material});
    }
    void library(std::size_t, std::string_view files) {
        if (files.empty()) throw GiveUp{};
        materialLines.push_back({true, files});
    }

    std::vector<MaterialLine> materialLines;

private:
    ObjCounts total_;
};

// The whole file in ranges of lines, or nullopt where WholeFilePass must read it.
std::optional<ObjLines> parseInRanges(std::string_view text, bool smooth, const ObjMaterialHooks& hooks,
                                      std::size_t rangeCount) {
    // Ranges end after a newline, so each holds whole lines.
    std::vector<std::string_view> ranges;
    std::size_t start = 0;
    for (std::size_t k = 1; k < rangeCount && start < text.size(); ++k) {
        std::size_t cut = std::max(start, text.size() / rangeCount * k);
        cut = text.find('\n', cut);
        if (cut == std::string_view::npos) break;
        ranges.push_back(text.substr(start, cut + 1 - start));
        start = cut + 1;
    }
    ranges.push_back(text.substr(start));
    const std::size_t n = ranges.size();

    std::vector<ObjCounts> counts(n);
    forEachRange(n, [&](std::size_t k) { counts[k] = countElements(ranges[k]); });
    ObjCounts total;
    std::vector<ObjCounts> before(n);
    for (std::size_t k = 0; k < n; ++k) {
        before[k] = total;
        total.vertices += counts[k].vertices;
        total.texcoords += counts[k].texcoords;
        total.normals += counts[k].normals;
        total.faces += counts[k].faces;
    }

    std::vector<ObjLines> parts(n);
    std::vector<RangePass> passes(n, RangePass(total));
    std::vector<std::exception_ptr> errors(n);
    forEachRange(n, [&](std::size_t k) {
        try {
            ObjLines& lines = parts[k];
            lines.sofar = before[k];
            // The first range's arrays become the whole file's: room for all of it.
            const ObjCounts& room = k == 0 ? total : counts[k];
            lines.vertices.reserve(3 * std::size_t(room.vertices));
            lines.normals.reserve(3 * std::size_t(room.normals));
            lines.faceStart.reserve(std::size_t(room.faces));
            lines.faceMaterial.reserve(std::size_t(room.faces));
            lines.corners.reserve(3 * std::size_t(room.faces));
            forEachLine(ranges[k], [&](std::size_t lineNo, Tokens& tokens, std::string_view tag) {
                parseObjLine(lineNo, tokens, tag, smooth, lines, passes[k]);
            });
        } catch (...) {
            errors[k] = std::current_exception();
        }
    });
    for (const std::exception_ptr& error : errors) {
        if (!error) continue;
        try {
            std::rethrow_exception(error);
        } catch (const GiveUp&) {
            return std::nullopt;
        } catch (const std::bad_alloc&) {  // the whole-file pass holds one copy, not the ranges and their join
            return std::nullopt;
        }
    }

    // Every line read without a problem: the room for the corners of polygons
    // (the first range reserved the rest; still free to give up), then the
    // material lines' calls in file order, the parts joined.
    ObjLines whole = std::move(parts[0]);
    try {
        std::size_t corners = 0;
        for (const ObjLines& part : parts) corners += part.corners.size();
        whole.corners.reserve(corners);
    } catch (const std::bad_alloc&) {
        return std::nullopt;
    }
    whole.sofar = total;
    int32_t material = -1;
    for (std::size_t k = 0; k < n; ++k) {
        const ObjLines& part = k == 0 ? whole : parts[k];
        std::vector<int32_t> ids;
        for (const MaterialLine& line : passes[k].materialLines) {
            if (line.library) {
                hooks.library(line.text);
            } else {
                material = hooks.use(line.text);
            }
            ids.push_back(material);
        }
        const int32_t inherited = k == 0 ? -1 : whole.material;
        if (k > 0) {
            const std::size_t cornerBase = whole.corners.size();
            whole.vertices.insert(whole.vertices.end(), part.vertices.begin(), part.vertices.end());
            whole.normals.insert(whole.normals.end(), part.normals.begin(), part.normals.end());
            whole.corners.insert(whole.corners.end(), part.corners.begin(), part.corners.end());
            for (const std::size_t first : part.faceStart) whole.faceStart.push_back(cornerBase + first);
            for (const int32_t local : part.faceMaterial)
                whole.faceMaterial.push_back(local < 0 ? inherited : ids[std::size_t(local)]);
        } else {
            for (int32_t& local : whole.faceMaterial) local = local < 0 ? -1 : ids[std::size_t(local)];
        }
        whole.material = material;
    }
    return whole;
}

// The mesh of what a pass read: each face split into triangles.
ObjText triangulate(ObjLines& lines, const std::string& name, const Location& where) {
    if (lines.sofar.vertices > std::numeric_limits<int32_t>::max() ||
        lines.sofar.normals > std::numeric_limits<int32_t>::max())
        where.fail(name + ": more vertices or normals than a mesh holds (2^31)");
    // Triangulation needs every vertex a face names, which a positive index
    // may define later: faces are kept as corners until the end.
    ObjText out;
    out.vertices = std::move(lines.vertices);
    out.normals = std::move(lines.normals);
    if (lines.corners.size() == 3 * lines.faceStart.size()) {  // triangles only: nothing to split
        out.corners = std::move(lines.corners);
        out.material = std::move(lines.faceMaterial);
        return out;
    }
    out.corners.reserve(lines.corners.size());
    out.material.reserve(lines.faceStart.size());
    Triangulator triangulator(out.vertices);
    lines.faceStart.push_back(lines.corners.size());
    for (std::size_t f = 0; f + 1 < lines.faceStart.size(); ++f) {
        const std::size_t before = out.corners.size();
        triangulator.split({lines.corners.data() + lines.faceStart[f], lines.faceStart[f + 1] - lines.faceStart[f]},
                           out.corners);
        out.material.insert(out.material.end(), (out.corners.size() - before) / 3, lines.faceMaterial[f]);
    }
    return out;
}

}  // namespace

std::optional<ObjText> parseObjTextInRanges(std::string_view text, const std::string& name, const Location& where,
                                            bool smooth, const ObjMaterialHooks& hooks, std::size_t ranges) {
    std::optional<ObjLines> read = parseInRanges(text, smooth, hooks, std::max<std::size_t>(ranges, 1));
    if (!read) return std::nullopt;
    return triangulate(*read, name, where);
}

ObjText parseObjText(std::string_view text, const std::string& name, const Location& where, bool smooth,
                     const ObjMaterialHooks& hooks, const ObjReadOptions& options) {
    const std::size_t ranges = std::min<std::size_t>(workerThreads(options.threads),
                                                     text.size() / std::max<std::size_t>(options.minRangeBytes, 1));
    if (ranges > 1) {
        if (std::optional<ObjText> read = parseObjTextInRanges(text, name, where, smooth, hooks, ranges)) return std::move(*read);
    }
    ObjLines lines;
    WholeFilePass pass(text, name, where, hooks);
    forEachLine(text, [&](std::size_t lineNo, Tokens& tokens, std::string_view tag) {
        parseObjLine(lineNo, tokens, tag, smooth, lines, pass);
    });
    pass.finish(lines.sofar);  // the whole file's counts now
    return triangulate(lines, name, where);
}

}  // namespace rt
