// XXH64 against the reference implementation: the expected values are what
// xxhsum -H1 (Debian's xxhash 0.8.1, Collet's own code) prints for the same
// bytes. The lengths reach every path: no stripe, whole 32-byte stripes, and
// tails of 8-, 4- and 1-byte steps.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "content_hash.h"

namespace rt::test {
namespace {

std::vector<std::byte> counting(size_t n, size_t repeats = 1) {
    std::vector<std::byte> bytes;
    for (size_t r = 0; r < repeats; ++r)
        for (size_t i = 0; i < n; ++i) bytes.push_back(std::byte(i));
    return bytes;
}

uint64_t of(const std::vector<std::byte>& bytes) { return xxh64(bytes); }

TEST(ContentHash, Xxh64AgreesWithTheReferenceImplementation) {
    EXPECT_EQ(of({}), 0xef46db3751d8e999ull);                                            // printf ''
    EXPECT_EQ(of({std::byte('a'), std::byte('b'), std::byte('c')}), 0x44bc2cf5ad770999ull);  // printf abc
    EXPECT_EQ(of(std::vector<std::byte>(1000)), 0x0e2b1ef27944075aull);  // 31 stripes and one word
    EXPECT_EQ(of(counting(256, 3)), 0x8e03c838c596036full);               // 24 stripes exactly
    EXPECT_EQ(of(counting(45)), 0x10fdd84d6409abdfull);                   // a stripe, a word, 4 bytes, 1 byte
    EXPECT_EQ(of(counting(7)), 0x14cc643f630c72d2ull);                    // 4 bytes and 3 single ones
    EXPECT_EQ(of(counting(63)), 0xe26aa9e2a95f8e4full);                   // a stripe, 3 words, 4, 3
}

TEST(ContentHash, EveryByteAndTheSplitIntoPiecesCount) {
    std::vector<std::byte> bytes = counting(100);
    const uint64_t whole = of(bytes);
    for (size_t i = 0; i < bytes.size(); ++i) {
        std::vector<std::byte> changed = bytes;
        changed[i] ^= std::byte(1);
        EXPECT_NE(of(changed), whole) << "byte " << i;
    }
    ContentHash oneHundred, fiftyFifty;
    oneHundred.add(bytes);
    fiftyFifty.add(std::span(bytes).first(50));
    fiftyFifty.add(std::span(bytes).subspan(50));
    EXPECT_NE(oneHundred.state, fiftyFifty.state);
}

}  // namespace
}  // namespace rt::test
