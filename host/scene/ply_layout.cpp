#include "ply_layout.h"

#include <algorithm>
#include <array>
#include <cstdlib>
#include <cstdint>
#include <cstring>
#include <optional>
#include <sstream>
#include <vector>

namespace rt {
namespace {

struct ScalarType {
    const char* name;
    const char* alias;
    std::size_t bytes;
    bool isSigned;
};

// A PLY scalar type, under either of its names; none for others.
std::optional<ScalarType> scalarType(const std::string& type) {
    static constexpr std::array<ScalarType, 8> kTypes{{{"char", "int8", 1, true},
                                                       {"uchar", "uint8", 1, false},
                                                       {"short", "int16", 2, true},
                                                       {"ushort", "uint16", 2, false},
                                                       {"int", "int32", 4, true},
                                                       {"uint", "uint32", 4, false},
                                                       {"float", "float32", 4, true},
                                                       {"double", "float64", 8, true}}};
    for (const ScalarType& t : kTypes)
        if (type == t.name || type == t.alias) return t;
    return std::nullopt;
}

struct Property {
    std::size_t bytes = 0;       // of a scalar, or of a list's items
    std::size_t countBytes = 0;  // of a list's count; 0 for a scalar
    bool itemSigned = false;
    bool isFaceCorners = false;  // a face's vertex_indices (vertex_index): each checked against the vertices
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
            // Legal anywhere by the format, but assimp 5.2 misreads the rest of
            // the header (and can crash) after one among the elements.
            if (!header.elements.empty())
                bad(keyword + " after the first element is not read (only before it)");
        } else if (keyword == "element") {
            Element element;
            if (!(words >> element.name >> element.count)) bad("expected \"element NAME COUNT\"");
            header.elements.push_back(element);
        } else if (keyword == "property") {
            if (header.elements.empty()) bad("a property before any element");
            std::string type, countType, itemType, propertyName;
            words >> type;
            Property property;
            if (type == "list") {
                words >> countType >> itemType >> propertyName;
                const auto count = scalarType(countType), item = scalarType(itemType);
                if (!count || !item) bad("unknown list type \"" + countType + " " + itemType + "\"");
                property = {item->bytes, count->bytes, item->isSigned, false};
                property.isFaceCorners = header.elements.back().name == "face" &&
                                         (propertyName == "vertex_indices" || propertyName == "vertex_index");
            } else {
                const auto scalar = scalarType(type);
                if (!scalar) bad("unknown property type \"" + type + "\"");
                property.bytes = scalar->bytes;
            }
            header.elements.back().properties.push_back(property);
        } else {
            // assimp 5.2 misreads (and can crash on) a header it does not expect.
            bad("\"" + keyword + "\" is not a PLY header keyword (format, comment, obj_info, element, property, "
                "end_header)");
        }
    }
    return header;
}

uint64_t readUnsigned(std::string_view bytes, std::size_t at, std::size_t size, bool bigEndian) {
    uint64_t value = 0;
    for (std::size_t i = 0; i < size; ++i) {
        const auto byte = static_cast<unsigned char>(bytes[at + (bigEndian ? i : size - 1 - i)]);
        value = value << 8 | byte;
    }
    return value;  // a signed count below 0 reads as huge, and runs past the end
}

int64_t readInteger(std::string_view bytes, std::size_t at, std::size_t size, bool isSigned, bool bigEndian) {
    const uint64_t raw = readUnsigned(bytes, at, size, bigEndian);
    if (!isSigned || size == 8) return int64_t(raw);
    const uint64_t sign = uint64_t(1) << (8 * size - 1);
    return int64_t(raw ^ sign) - int64_t(sign);
}

uint64_t vertexCount(const Header& header) {
    for (const Element& element : header.elements)
        if (element.name == "vertex") return element.count;
    return 0;
}

// assimp 5.2 neither checks a face's corners against the vertices nor copes
// with a face of fewer than 3 (both crash it); `where` is "byte N" or "LINE".
struct FaceCheck {
    uint64_t vertices;
    const std::string& name;
    const Location& location;

    void corners(uint64_t count, uint64_t face, const std::string& where) const {
        if (count < 3)
            location.fail(name + ":" + where + ": face " + std::to_string(face + 1) + " has " + std::to_string(count) +
                          " corner(s); a face needs 3 or more");
    }
    void corner(int64_t index, uint64_t face, const std::string& where) const {
        if (index < 0 || uint64_t(index) >= vertices)
            location.fail(name + ":" + where + ": face " + std::to_string(face + 1) + " refers to vertex " +
                          std::to_string(index) + ", which does not exist (" + std::to_string(vertices) +
                          " vertices)");
    }
};

void requireBinaryBody(std::string_view bytes, const Header& header, bool bigEndian, const std::string& name,
                       const Location& where) {
    const FaceCheck faces{vertexCount(header), name, where};
    std::size_t at = header.bodyStart;
    for (const Element& element : header.elements) {
        for (uint64_t row = 0; row < element.count; ++row) {
            const std::size_t rowStart = at;
            for (const Property& p : element.properties) {
                uint64_t need = p.countBytes ? p.countBytes : p.bytes;
                uint64_t items = 0;
                if (p.countBytes && need <= bytes.size() - at) {
                    items = readUnsigned(bytes, at, p.countBytes, bigEndian);
                    need += items * p.bytes;  // no overflow: items < 2^64 / 8 as no count is wider than 4 bytes
                }
                if (need > bytes.size() - at)
                    where.fail(name + ": byte " + std::to_string(rowStart) + ": " + element.name + " " +
                               std::to_string(row + 1) + " of the " + std::to_string(element.count) +
                               " the header declares runs past the end of the file (" +
                               std::to_string(bytes.size()) + " bytes)");
                if (p.isFaceCorners) {
                    const std::string place = " byte " + std::to_string(at);
                    faces.corners(items, row, place);
                    for (uint64_t i = 0; i < items; ++i)
                        faces.corner(readInteger(bytes, at + p.countBytes + i * p.bytes, p.bytes, p.itemSigned,
                                                 bigEndian),
                                     row, place);
                }
                at += std::size_t(need);
            }
        }
    }
}

void requireAsciiBody(std::string_view bytes, const Header& header, const std::string& name, const Location& where) {
    std::size_t at = header.bodyStart;
    std::size_t lineNo = header.bodyLine;
    auto nextNumber = [&](const Element& element, uint64_t row) {
        for (;;) {
            while (at < bytes.size() && (bytes[at] == ' ' || bytes[at] == '\t' || bytes[at] == '\r')) ++at;
            if (at < bytes.size() && bytes[at] == '\n') {
                ++at;
                ++lineNo;
                continue;
            }
            break;
        }
        if (at >= bytes.size())
            where.fail(name + ":" + std::to_string(lineNo) + ": " + element.name + " " + std::to_string(row + 1) +
                       " of the " + std::to_string(element.count) +
                       " the header declares is missing: the file ends first");
        const std::size_t start = at;
        while (at < bytes.size() && !std::strchr(" \t\r\n", bytes[at])) ++at;
        return bytes.substr(start, at - start);
    };
    const FaceCheck faces{vertexCount(header), name, where};
    auto integer = [](std::string_view token) { return std::strtoll(std::string(token).c_str(), nullptr, 10); };
    for (const Element& element : header.elements) {
        for (uint64_t row = 0; row < element.count; ++row) {
            for (const Property& p : element.properties) {
                const std::string_view first = nextNumber(element, row);
                if (!p.countBytes) continue;
                const int64_t items = integer(first);
                if (p.isFaceCorners) faces.corners(uint64_t(std::max<int64_t>(items, 0)), row, std::to_string(lineNo));
                for (int64_t i = 0; i < items; ++i) {
                    const std::string_view item = nextNumber(element, row);
                    if (p.isFaceCorners) faces.corner(integer(item), row, std::to_string(lineNo));
                }
            }
        }
    }
}

}  // namespace

void requirePlyLayout(std::string_view bytes, const std::string& name, const Location& where) {
    const Header header = parseHeader(bytes, name, where);
    if (header.format == "ascii") requireAsciiBody(bytes, header, name, where);
    else if (header.format == "binary_little_endian") requireBinaryBody(bytes, header, false, name, where);
    else if (header.format == "binary_big_endian") requireBinaryBody(bytes, header, true, name, where);
    else where.fail(name + ":2: unknown PLY format \"" + header.format + "\"");
}

}  // namespace rt
