#include <gtest/gtest.h>

#include "text_position.h"

namespace rt {
namespace {

TEST(TextPosition, CountsLinesAndColumnsFromOne) {
    const std::string_view text = "ab\ncd\n\nx";
    EXPECT_EQ(toString(positionOfByte(text, 0)), "1:1");
    EXPECT_EQ(toString(positionOfByte(text, 1)), "1:2");
    EXPECT_EQ(toString(positionOfByte(text, 2)), "1:3");  // the newline itself ends line 1
    EXPECT_EQ(toString(positionOfByte(text, 3)), "2:1");
    EXPECT_EQ(toString(positionOfByte(text, 6)), "3:1");
    EXPECT_EQ(toString(positionOfByte(text, 7)), "4:1");
}

TEST(TextPosition, EndOfInputIsAfterTheLastCharacter) {
    EXPECT_EQ(toString(positionOfByte("ab\nc", 4)), "2:2");
    EXPECT_EQ(toString(positionOfByte("", 0)), "1:1");
    EXPECT_EQ(toString(positionOfByte("ab", 99)), "1:3");
}

TEST(TextPosition, ColumnsCountCodePointsNotBytes) {
    // "é" is 2 bytes and "€" 3; the x after them is the 4th character.
    const std::string_view text =
        "\xC3\xA9\xE2\x82\xAC"
        "ax";
    EXPECT_EQ(toString(positionOfByte(text, 6)), "1:4");
}

TEST(Utf8, AcceptsWellFormedText) {
    EXPECT_FALSE(findInvalidUtf8("plain ascii").has_value());
    EXPECT_FALSE(findInvalidUtf8("\xC3\xA9 \xE2\x82\xAC \xF0\x9F\x98\x80 \xF4\x8F\xBF\xBF").has_value());
    EXPECT_FALSE(findInvalidUtf8("").has_value());
}

TEST(Utf8, FindsTheFirstBadSequence) {
    EXPECT_EQ(findInvalidUtf8("ab\x80"), 2u);            // lone continuation byte
    EXPECT_EQ(findInvalidUtf8("a\xC0\x80"), 1u);         // overlong NUL
    EXPECT_EQ(findInvalidUtf8("\xE0\x80\x80"), 0u);      // overlong 3-byte form
    EXPECT_EQ(findInvalidUtf8("x\xED\xA0\x80"), 1u);     // UTF-16 surrogate U+D800
    EXPECT_EQ(findInvalidUtf8("\xF4\x90\x80\x80"), 0u);  // above U+10FFFF
    EXPECT_EQ(findInvalidUtf8("ok\xE2\x82"), 2u);        // truncated at end of text
    EXPECT_EQ(findInvalidUtf8("\xC3(\xA9"), 0u);         // lead byte without continuation
    EXPECT_EQ(findInvalidUtf8("\xFF"), 0u);
}

}  // namespace
}  // namespace rt
