#include "ply_reader.h"

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <sstream>
#include <type_traits>
#include <vector>

namespace rt {
namespace {

enum class Number : uint8_t { Signed, Unsigned, Real };

struct ScalarType {
    const char* name;
    const char* alias;
    uint8_t bytes;
    Number number;
};

// A PLY scalar type, under either of its names; none for others.
std::optional<ScalarType> scalarType(const std::string& type) {
    static constexpr std::array<ScalarType, 8> kTypes{{{"char", "int8", 1, Number::Signed},
                                                       {"uchar", "uint8", 1, Number::Unsigned},
                                                       {"short", "int16", 2, Number::Signed},
                                                       {"ushort", "uint16", 2, Number::Unsigned},
                                                       {"int", "int32", 4, Number::Signed},
                                                       {"uint", "uint32", 4, Number::Unsigned},
                                                       {"float", "float32", 4, Number::Real},
                                                       {"double", "float64", 8, Number::Real}}};
    for (const ScalarType& t : kTypes)
        if (type == t.name || type == t.alias) return t;
    return std::nullopt;
}

// What the reader keeps of a property: a vertex coordinate or normal
// component (its slot in Vertex order), a face's corner list, or nothing.
constexpr int kSkipped = -1;
constexpr int kFaceCorners = -2;
constexpr std::array<const char*, 6> kVertexSlots{"x", "y", "z", "nx", "ny", "nz"};

struct Property {
    ScalarType type{};                // of a scalar, or of a list's items
    std::optional<ScalarType> count;  // a list's count
    int keep = kSkipped;
};

struct Element {
    std::string name;
    uint64_t count = 0;
    std::vector<Property> properties;
};

struct Header {
    std::string format;
    std::vector<Element> elements;
    std::size_t bodyStart = 0;
    std::size_t bodyLine = 0;  // the line number of the body's first line
    std::size_t commentLike = 0, firstCommentLike = 0;  // unknown lines before the first element
};

Header parseHeader(std::string_view bytes, const std::string& name, const Location& where) {
    Header header;
    std::size_t lineNo = 0;
    for (std::size_t start = 0;;) {
        const std::size_t end = bytes.find('\n', start);
        if (end == std::string_view::npos) where.fail(name + ": the PLY header has no end_header line");
        std::string line(bytes.substr(start, end - start));
        if (!line.empty() && line.back() == '\r') line.pop_back();
        start = end + 1;
        ++lineNo;
        auto bad = [&](const std::string& why) { where.fail(name + ":" + std::to_string(lineNo) + ": " + why); };
        std::istringstream words(line);
        std::string keyword;
        words >> keyword;
        if (keyword == "end_header") {
            header.bodyStart = start;
            header.bodyLine = lineNo + 1;
            break;
        }
        if (lineNo == 1) {
            if (keyword != "ply") bad("expected \"ply\"");
        } else if (keyword == "format") {
            if (!header.format.empty() || !header.elements.empty()) bad("a second format line");
            words >> header.format;
        } else if (keyword == "comment" || keyword == "obj_info") {
        } else if (keyword == "element") {
            Element element;
            if (!(words >> element.name >> element.count)) bad("expected \"element NAME COUNT\"");
            header.elements.push_back(element);
        } else if (keyword == "property") {
            if (header.elements.empty()) bad("a property before any element");
            Element& element = header.elements.back();
            std::string type, countType, itemType, propertyName;
            words >> type;
            Property property;
            if (type == "list") {
                words >> countType >> itemType >> propertyName;
                const auto count = scalarType(countType), item = scalarType(itemType);
                if (!count || !item || count->number == Number::Real || item->number == Number::Real)
                    bad("unknown list type \"" + countType + " " + itemType + "\" (a list's count and items are "
                        "integers)");
                property.type = *item;
                property.count = count;
                if (element.name == "face" && (propertyName == "vertex_indices" || propertyName == "vertex_index"))
                    property.keep = kFaceCorners;
            } else {
                const auto scalar = scalarType(type);
                if (!scalar) bad("unknown property type \"" + type + "\"");
                words >> propertyName;
                property.type = *scalar;
                if (element.name == "vertex")
                    for (std::size_t slot = 0; slot < kVertexSlots.size(); ++slot)
                        if (propertyName == kVertexSlots[slot]) property.keep = int(slot);
            }
            element.properties.push_back(property);
        } else if (header.elements.empty() && lineNo > 1) {
            // Before any element, a line of no keyword can only be a note
            // (Blender 2.4 wrote "Created by Blender3D ..."); assimp reads it
            // as a comment, and so does this reader, with a warning. After
            // one it could be a misspelled element or property, whose loss
            // would misread the body: an error.
            if (header.commentLike++ == 0) header.firstCommentLike = lineNo;
        } else {
            bad("\"" + keyword + "\" is not a PLY header keyword (format, comment, obj_info, element, property, "
                "end_header)");
        }
    }
    return header;
}

// The binary body: values at a byte offset, each row's extent checked
// before it is read; `place` is the byte offset messages give.
class BinaryBody {
public:
    BinaryBody(std::string_view bytes, std::size_t start, bool bigEndian, const std::string& name,
               const Location& where)
        : bytes_(bytes), at_(start), bigEndian_(bigEndian), name_(name), where_(where) {}

    void beginRow(const Element& element, uint64_t row) {
        element_ = &element;
        row_ = row;
        rowStart_ = at_;
    }
    // The whole of `size` bytes from here lies inside the file.
    void need(uint64_t size) const {
        if (size > bytes_.size() - at_)
            where_.fail(name_ + ": byte " + std::to_string(rowStart_) + ": " + element_->name + " " +
                        std::to_string(row_ + 1) + " of the " + std::to_string(element_->count) +
                        " the header declares runs past the end of the file (" + std::to_string(bytes_.size()) +
                        " bytes)");
    }
    double real(const ScalarType& type) {
        need(type.bytes);
        return type.number == Number::Real ? decodeReal(type) : double(decodeInteger(type));
    }
    int64_t integer(const ScalarType& type) {  // of an integer type: list counts and items are
        need(type.bytes);
        return decodeInteger(type);
    }
    void skip(const ScalarType& type, uint64_t items = 1) {
        need(items * type.bytes);  // no overflow: items < 2^32 (no count is wider than 4 bytes)
        at_ += std::size_t(items * type.bytes);
    }
    // A list's count; the items it counts are checked to lie in the file too.
    int64_t listCount(const Property& property) {
        listPlace_ = at_;
        const int64_t items = integer(*property.count);
        if (items > 0) need(uint64_t(items) * property.type.bytes);
        return items;
    }
    // Where the last list began, for messages.
    std::string listPlace() const { return " byte " + std::to_string(listPlace_); }

private:
    uint64_t raw(std::size_t size) {
        const char* p = bytes_.data() + at_;
        at_ += size;
        uint64_t value = 0;
        if (!bigEndian_ && std::endian::native == std::endian::little) {
            // The common case, one load of a size the compiler knows.
            switch (size) {
                case 1: return uint64_t(static_cast<unsigned char>(*p));
                case 2: { uint16_t v; std::memcpy(&v, p, 2); return v; }
                case 4: { uint32_t v; std::memcpy(&v, p, 4); return v; }
                case 8: std::memcpy(&value, p, 8); return value;
                default: break;
            }
        }
        for (std::size_t i = 0; i < size; ++i)
            value |= uint64_t(static_cast<unsigned char>(p[i])) << (8 * (bigEndian_ ? size - 1 - i : i));
        return value;
    }
    int64_t decodeInteger(const ScalarType& type) {
        const uint64_t value = raw(type.bytes);
        if (type.number == Number::Unsigned || type.bytes == 8) return int64_t(value);
        const uint64_t sign = uint64_t(1) << (8 * type.bytes - 1);
        return int64_t(value ^ sign) - int64_t(sign);
    }
    double decodeReal(const ScalarType& type) {
        if (type.bytes == 4) return double(std::bit_cast<float>(uint32_t(raw(4))));
        return std::bit_cast<double>(raw(8));
    }

    std::string_view bytes_;
    std::size_t at_;
    bool bigEndian_;
    const std::string& name_;
    const Location& where_;
    const Element* element_ = nullptr;
    uint64_t row_ = 0;
    std::size_t rowStart_ = 0;
    std::size_t listPlace_ = 0;
};

// The ASCII body: whitespace-separated numbers, rows by line numbers in
// messages; `place` is the current line.
class AsciiBody {
public:
    AsciiBody(std::string_view bytes, std::size_t start, std::size_t line, const std::string& name,
              const Location& where)
        : bytes_(bytes), at_(start), line_(line), name_(name), where_(where) {}

    void beginRow(const Element& element, uint64_t row) {
        element_ = &element;
        row_ = row;
    }
    double real(const ScalarType&) { return number<double>("a number"); }
    int64_t integer(const ScalarType&) { return number<int64_t>("a whole number"); }
    void skip(const ScalarType&, uint64_t items = 1) {
        for (uint64_t i = 0; i < items; ++i) next();
    }
    int64_t listCount(const Property& property) {
        const int64_t items = integer(*property.count);
        listLine_ = line_;
        return items;
    }
    // The line of the last list's count, for messages.
    std::string listPlace() const { return std::to_string(listLine_); }

private:
    template <class T>
    T number(const char* expected) {
        const std::string_view token = next();
        T value{};
        const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
        if (error != std::errc() || end != token.data() + token.size())
            fail(quotedExcerpt(token) + " is not " + expected);
        return value;
    }
    [[noreturn]] void fail(const std::string& why) const {
        where_.fail(name_ + ":" + std::to_string(line_) + ": " + element_->name + " " + std::to_string(row_ + 1) +
                    ": " + why);
    }
    std::string_view next() {
        for (;;) {
            while (at_ < bytes_.size() && (bytes_[at_] == ' ' || bytes_[at_] == '\t' || bytes_[at_] == '\r')) ++at_;
            if (at_ < bytes_.size() && bytes_[at_] == '\n') {
                ++at_;
                ++line_;
                continue;
            }
            break;
        }
        if (at_ >= bytes_.size())
            where_.fail(name_ + ":" + std::to_string(line_) + ": " + element_->name + " " + std::to_string(row_ + 1) +
                        " of the " + std::to_string(element_->count) +
                        " the header declares is missing: the file ends first");
        const std::size_t start = at_;
        while (at_ < bytes_.size() && !std::strchr(" \t\r\n", bytes_[at_])) ++at_;
        return bytes_.substr(start, at_ - start);
    }

    std::string_view bytes_;
    std::size_t at_;
    std::size_t line_;
    const std::string& name_;
    const Location& where_;
    const Element* element_ = nullptr;
    uint64_t row_ = 0;
    std::size_t listLine_ = 0;
};

// How many of `element`'s rows the rest of the file could hold at most, so
// that a count that lies allocates no more than the file's size allows: a
// binary row takes its scalars' and list counts' bytes (and a face's 3
// corners at least), an ASCII row a number and a separator per property (a
// face "3 a b c").
std::size_t rowsThatFit(const Element& element, std::size_t bodyBytes, bool binary) {
    std::size_t rowBytes = 0;
    for (const Property& p : element.properties) {
        const std::size_t corners = p.keep == kFaceCorners ? 3 : 0;
        rowBytes += binary ? (p.count ? p.count->bytes + corners * p.type.bytes : p.type.bytes) : 2 + 2 * corners;
    }
    return std::size_t(std::min<uint64_t>(element.count, bodyBytes / rowBytes + 2));
}

uint64_t vertexCount(const Header& header) {
    for (const Element& element : header.elements)
        if (element.name == "vertex") return element.count;
    return 0;
}

// The vertices (6 floats each: x y z nx ny nz) and the triangles' corners.
struct Decoded {
    std::vector<float> vertices;
    std::vector<uint32_t> corners;  // 3 per triangle
    bool hasNormals = false;
};

template <class Body>
Decoded decodeBody(Body& body, const Header& header, std::size_t bodyBytes, const std::string& name,
                   const Location& where) {
    constexpr bool binary = std::is_same_v<Body, BinaryBody>;
    const uint64_t vertices = vertexCount(header);
    if (vertices > std::numeric_limits<uint32_t>::max())
        where.fail(name + ": " + std::to_string(vertices) + " vertices; a mesh holds at most 2^32 - 1");
    Decoded out;
    bool seenVertex = false;
    for (const Element& element : header.elements) {
        // An element of no properties takes no bytes (binary) or one empty
        // line (ASCII, which the tokenizer skips anyway): nothing to walk.
        if (element.properties.empty()) continue;
        const bool isVertex = element.name == "vertex" && !seenVertex;
        seenVertex |= element.name == "vertex";
        unsigned slotsSeen = 0;
        if (isVertex) {
            for (const Property& p : element.properties)
                if (p.keep >= 0 && !p.count) slotsSeen |= 1u << p.keep;
            if ((slotsSeen & 7u) != 7u) where.fail(name + ": the vertex element lacks an x, y or z property");
            out.hasNormals = (slotsSeen & 0x38u) == 0x38u;
            out.vertices.resize(6 * rowsThatFit(element, bodyBytes, binary));
        }
        if (element.name == "face") out.corners.reserve(out.corners.size() + 3 * rowsThatFit(element, bodyBytes, binary));
        float* vertex = out.vertices.data();
        for (uint64_t row = 0; row < element.count; ++row) {
            body.beginRow(element, row);
            for (const Property& p : element.properties) {
                if (!p.count) {
                    if (isVertex && p.keep >= 0) vertex[p.keep] = float(body.real(p.type));
                    else body.skip(p.type);
                    continue;
                }
                const int64_t items = body.listCount(p);
                // Where the list's count stood, for messages (spelt out only for one).
                auto place = [&body] { return body.listPlace(); };
                if (p.keep != kFaceCorners) {
                    if (items < 0)
                        where.fail(name + ":" + place() + ": " + element.name + " " + std::to_string(row + 1) +
                                   " has a list of " + std::to_string(items) + " items");
                    body.skip(p.type, uint64_t(items));
                    continue;
                }
                if (items < 3)
                    where.fail(name + ":" + place() + ": face " + std::to_string(row + 1) + " has " +
                               std::to_string(items) + " corner(s); a face needs 3 or more");
                uint32_t first = 0, previous = 0;
                for (int64_t i = 0; i < items; ++i) {
                    const int64_t index = body.integer(p.type);
                    if (index < 0 || uint64_t(index) >= vertices)
                        where.fail(name + ":" + place() + ": face " + std::to_string(row + 1) + " refers to vertex " +
                                   std::to_string(index) + ", which does not exist (" + std::to_string(vertices) +
                                   " vertices)");
                    const auto corner = uint32_t(index);
                    if (i == 0) first = corner;
                    if (i >= 2) out.corners.insert(out.corners.end(), {first, previous, corner});
                    previous = corner;
                }
            }
            if (isVertex) vertex += 6;
        }
    }
    return out;
}

}  // namespace

MeshReadResult readPly(std::string_view bytes, const std::string& name, const Location& where) {
    const Header header = parseHeader(bytes, name, where);
    Decoded decoded;
    if (header.format == "ascii") {
        AsciiBody body(bytes, header.bodyStart, header.bodyLine, name, where);
        decoded = decodeBody(body, header, bytes.size() - header.bodyStart, name, where);
    } else if (header.format == "binary_little_endian" || header.format == "binary_big_endian") {
        BinaryBody body(bytes, header.bodyStart, header.format == "binary_big_endian", name, where);
        decoded = decodeBody(body, header, bytes.size() - header.bodyStart, name, where);
    } else {
        where.fail(name + ":2: unknown PLY format \"" + header.format + "\"");
    }
    MeshReadResult result;
    result.commentLikeHeaderLines = header.commentLike;
    result.firstCommentLikeLine = header.firstCommentLike;
    // Indexed: each vertex is transformed once, not once per corner.
    const std::size_t vertices = decoded.vertices.size() / 6;
    result.positions.resize(vertices);
    if (decoded.hasNormals) result.normals.resize(vertices);
    else result.meshWithoutNormals = "its vertex element (no nx, ny, nz)";
    for (std::size_t i = 0; i < vertices; ++i) {
        const float* v = &decoded.vertices[6 * i];
        result.positions[i] = {v[0], v[1], v[2]};
        if (decoded.hasNormals) result.normals[i] = {v[3], v[4], v[5]};
    }
    // A PLY's positions are per vertex, so without corners it has no
    // triangles (the caller would read its vertices as a triangle soup).
    if (decoded.corners.empty())
        where.fail(name + ": the mesh has no triangles (no face element with a vertex_indices list)");
    result.corners = std::move(decoded.corners);
    return result;
}

}  // namespace rt
