// Byte offsets in scene text -> the line:column a person finds in an editor.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace rt {

struct TextPosition {
    std::size_t line = 1;    // 1-based
    std::size_t column = 1;  // 1-based, counted in UTF-8 code points, tab = 1
};

// Position of the byte at offset (offset == text.size() is the end of input).
// Columns count code points so a message matches the cursor column of an editor.
TextPosition positionOfByte(std::string_view text, std::size_t offset);

// "line:column", the <where> part of a SceneError for text-level problems.
std::string toString(TextPosition position);

// Offset of the first byte that is not part of well-formed UTF-8 (Unicode 15,
// table 3-7: no overlong forms, no surrogates, nothing above U+10FFFF).
std::optional<std::size_t> findInvalidUtf8(std::string_view text);

}  // namespace rt
