// XXH64 (Yann Collet's xxHash, 64-bit variant, as its specification
// xxhash_spec.md defines it): a fast content hash for fingerprints, not a
// defence against forgery. Four independent lanes of 8-byte words, so a
// 100 MB scene hashes in a few hundredths of a second where a byte-at-a-time
// hash took a tenth.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>

namespace rt {

namespace xxh64_detail {
constexpr uint64_t kPrime1 = 0x9E3779B185EBCA87ull;
constexpr uint64_t kPrime2 = 0xC2B2AE3D27D4EB4Full;
constexpr uint64_t kPrime3 = 0x165667B19E3779F9ull;
constexpr uint64_t kPrime4 = 0x85EBCA77C2B2AE63ull;
constexpr uint64_t kPrime5 = 0x27D4EB2F165667C5ull;

// Little-endian reads, whatever the host's byte order.
inline uint64_t read64(const std::byte* p) {
    uint64_t v;
    std::memcpy(&v, p, 8);
    if constexpr (std::endian::native == std::endian::big) v = __builtin_bswap64(v);
    return v;
}
inline uint32_t read32(const std::byte* p) {
    uint32_t v;
    std::memcpy(&v, p, 4);
    if constexpr (std::endian::native == std::endian::big) v = __builtin_bswap32(v);
    return v;
}
inline uint64_t round(uint64_t acc, uint64_t input) { return std::rotl(acc + input * kPrime2, 31) * kPrime1; }
inline uint64_t mergeRound(uint64_t acc, uint64_t lane) { return (acc ^ round(0, lane)) * kPrime1 + kPrime4; }
}  // namespace xxh64_detail

inline uint64_t xxh64(std::span<const std::byte> bytes, uint64_t seed = 0) {
    using namespace xxh64_detail;
    const std::byte* p = bytes.data();
    const std::byte* const end = p + bytes.size();
    uint64_t h;
    if (bytes.size() >= 32) {
        uint64_t v1 = seed + kPrime1 + kPrime2, v2 = seed + kPrime2, v3 = seed, v4 = seed - kPrime1;
        for (; end - p >= 32; p += 32) {
            v1 = round(v1, read64(p));
            v2 = round(v2, read64(p + 8));
            v3 = round(v3, read64(p + 16));
            v4 = round(v4, read64(p + 24));
        }
        h = std::rotl(v1, 1) + std::rotl(v2, 7) + std::rotl(v3, 12) + std::rotl(v4, 18);
        h = mergeRound(h, v1);
        h = mergeRound(h, v2);
        h = mergeRound(h, v3);
        h = mergeRound(h, v4);
    } else {
        h = seed + kPrime5;
    }
    h += uint64_t(bytes.size());
    for (; end - p >= 8; p += 8) h = std::rotl(h ^ round(0, read64(p)), 27) * kPrime1 + kPrime4;
    if (end - p >= 4) {
        h = std::rotl(h ^ (uint64_t(read32(p)) * kPrime1), 23) * kPrime2 + kPrime3;
        p += 4;
    }
    for (; p < end; ++p) h = std::rotl(h ^ (uint64_t(std::to_integer<uint8_t>(*p)) * kPrime5), 11) * kPrime1;
    h ^= h >> 33;
    h *= kPrime2;
    h ^= h >> 29;
    h *= kPrime3;
    h ^= h >> 32;
    return h;
}

// A hash of a sequence of pieces: each piece's XXH64, seeded with the hash so far.
struct ContentHash {
    uint64_t state = 0;
    void add(std::span<const std::byte> bytes) { state = xxh64(bytes, state); }
    template <class T>
    void addValue(const T& value) {
        add(std::as_bytes(std::span(&value, 1)));
    }
};

}  // namespace rt
