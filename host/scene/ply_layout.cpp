#include "ply_layout.h"

#include <array>
#include <cstdint>
#include <cstring>
#include <optional>
#include <sstream>
#include <vector>

namespace rt {
namespace {

// Bytes of a PLY scalar type, under either of its names; none for others.
std::optional<std::size_t> scalarBytes(const std::string& type) {
    struct Type {
        const char* name;
        const char* alias;
        std::size_t bytes;
    };
    static constexpr std::array<Type, 8> kTypes{{{"char", "int8", 1}, {"uchar", "uint8", 1}, {"short", "int16", 2},
                                                 {"ushort", "uint16", 2}, {"int", "int32", 4}, {"uint", "uint32", 4},
                                                 {"float", "float32", 4}, {"double", "float64", 8}}};
    for (const Type& t : kTypes)
        if (type == t.name || type == t.alias) return t.bytes;
    return std::nullopt;
}

struct Property {
    std::size_t bytes = 0;       // of a scalar, or of a list's items
    std::size_t countBytes = 0;  // of a list's count; 0 for a scalar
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
        if (keyword == "format") {
            words >> header.format;
        } else if (keyword == "element") {
            Element element;
            if (!(words >> element.name >> element.count)) bad("expected \"element NAME COUNT\"");
            header.elements.push_back(element);
        } else if (keyword == "property") {
            if (header.elements.empty()) bad("a property before any element");
            std::string type, countType, itemType;
            words >> type;
            Property property;
            if (type == "list") {
                words >> countType >> itemType;
                const auto count = scalarBytes(countType), item = scalarBytes(itemType);
                if (!count || !item) bad("unknown list type \"" + countType + " " + itemType + "\"");
                property = {*item, *count};
            } else {
                const auto bytesOf = scalarBytes(type);
                if (!bytesOf) bad("unknown property type \"" + type + "\"");
                property.bytes = *bytesOf;
            }
            header.elements.back().properties.push_back(property);
        }
    }
    return header;
}

uint64_t readCount(std::string_view bytes, std::size_t at, std::size_t size, bool bigEndian) {
    uint64_t value = 0;
    for (std::size_t i = 0; i < size; ++i) {
        const auto byte = static_cast<unsigned char>(bytes[at + (bigEndian ? i : size - 1 - i)]);
        value = value << 8 | byte;
    }
    return value;  // a signed count below 0 reads as huge, and runs past the end
}

void requireBinaryBody(std::string_view bytes, const Header& header, bool bigEndian, const std::string& name,
                       const Location& where) {
    std::size_t at = header.bodyStart;
    for (const Element& element : header.elements) {
        for (uint64_t row = 0; row < element.count; ++row) {
            const std::size_t rowStart = at;
            for (const Property& p : element.properties) {
                uint64_t need = p.countBytes ? p.countBytes : p.bytes;
                if (p.countBytes && need <= bytes.size() - at)
                    need += readCount(bytes, at, p.countBytes, bigEndian) * p.bytes;
                if (need > bytes.size() - at)
                    where.fail(name + ": byte " + std::to_string(rowStart) + ": " + element.name + " " +
                               std::to_string(row + 1) + " of the " + std::to_string(element.count) +
                               " the header declares runs past the end of the file (" +
                               std::to_string(bytes.size()) + " bytes)");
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
    for (const Element& element : header.elements) {
        for (uint64_t row = 0; row < element.count; ++row) {
            for (const Property& p : element.properties) {
                const std::string_view first = nextNumber(element, row);
                if (!p.countBytes) continue;
                const uint64_t items = std::strtoull(std::string(first).c_str(), nullptr, 10);
                for (uint64_t i = 0; i < items; ++i) nextNumber(element, row);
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
