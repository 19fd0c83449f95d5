#include "text_position.h"

#include <algorithm>

namespace rt {

namespace {

bool isContinuationByte(unsigned char byte) {
    return (byte & 0xC0u) == 0x80u;
}

}  // namespace

TextPosition positionOfByte(std::string_view text, std::size_t offset) {
    offset = std::min(offset, text.size());
    TextPosition position;
    for (std::size_t i = 0; i < offset; ++i) {
        const auto byte = static_cast<unsigned char>(text[i]);
        if (byte == '\n') {
            ++position.line;
            position.column = 1;
        } else if (!isContinuationByte(byte)) {
            ++position.column;
        }
    }
    return position;
}

std::string toString(TextPosition position) {
    return std::to_string(position.line) + ":" + std::to_string(position.column);
}

std::optional<std::size_t> findInvalidUtf8(std::string_view text) {
    std::size_t i = 0;
    while (i < text.size()) {
        const auto lead = static_cast<unsigned char>(text[i]);
        // Sequence length and the allowed range of the second byte, which is
        // where overlong forms, surrogates and values past U+10FFFF are excluded.
        std::size_t length = 0;
        unsigned char secondMin = 0x80, secondMax = 0xBF;
        if (lead < 0x80) {
            length = 1;
        } else if (lead >= 0xC2 && lead <= 0xDF) {
            length = 2;
        } else if (lead >= 0xE0 && lead <= 0xEF) {
            length = 3;
            if (lead == 0xE0) secondMin = 0xA0;
            if (lead == 0xED) secondMax = 0x9F;
        } else if (lead >= 0xF0 && lead <= 0xF4) {
            length = 4;
            if (lead == 0xF0) secondMin = 0x90;
            if (lead == 0xF4) secondMax = 0x8F;
        } else {
            return i;
        }
        if (i + length > text.size()) return i;
        for (std::size_t k = 1; k < length; ++k) {
            const auto byte = static_cast<unsigned char>(text[i + k]);
            const bool ok = k == 1 ? (byte >= secondMin && byte <= secondMax) : isContinuationByte(byte);
            if (!ok) return i;
        }
        i += length;
    }
    return std::nullopt;
}

}  // namespace rt
