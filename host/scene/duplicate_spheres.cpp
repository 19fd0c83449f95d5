#include "duplicate_spheres.h"

#include <algorithm>
#include <array>
#include <bit>
#include <utility>

namespace rt {

namespace {

struct Keyed {
    std::array<float, 4> key;  // center, radius; + 0.0f turned -0 into 0
    std::uint32_t entry;
};

Keyed keyedOf(const Sphere& s, std::uint32_t entry) {
    return {{s.center.x + 0.0f, s.center.y + 0.0f, s.center.z + 0.0f, s.radius + 0.0f}, entry};
}

// Sorts by key, ties by entry, so each run of equal spheres starts with the
// first one, and appends each later sphere of a run.
void appendDuplicates(std::vector<Keyed>& keyed, std::vector<DuplicateSphere>& duplicates) {
    std::sort(keyed.begin(), keyed.end(),
              [](const Keyed& a, const Keyed& b) { return a.key != b.key ? a.key < b.key : a.entry < b.entry; });
    for (std::size_t run = 0; run < keyed.size();) {
        std::size_t next = run + 1;
        for (; next < keyed.size() && keyed[next].key == keyed[run].key; ++next)
            duplicates.push_back({keyed[next].entry, keyed[run].entry});
        run = next;
    }
}

// 32 bits of the key's bits, well mixed (the murmur3 finaliser per word).
std::uint32_t hashOf(const Keyed& k) {
    std::uint32_t h = 0x9E3779B9u;
    for (const float f : k.key) {
        h ^= std::bit_cast<std::uint32_t>(f);
        h ^= h >> 16;
        h *= 0x85EBCA6Bu;
        h ^= h >> 13;
        h *= 0xC2B2AE35u;
        h ^= h >> 16;
    }
    return h;
}

}  // namespace

// Equal spheres have equal hashes, so a radix sort of (hash, index) pairs (two
// passes of 16 bits: linear, where a comparison sort of the whole keys was 15 %
// of a million-sphere load) brings them together; only the few runs of equal
// hashes, true duplicates and collisions, are sorted by their keys.
std::vector<DuplicateSphere> findDuplicateSpheres(std::span<const Sphere> spheres,
                                                  std::span<const std::uint32_t> entries) {
    struct Hashed {
        std::uint32_t hash;
        std::uint32_t index;  // into spheres
    };
    std::vector<Hashed> order(spheres.size()), scratch(spheres.size());
    for (std::size_t i = 0; i < spheres.size(); ++i)
        order[i] = {hashOf(keyedOf(spheres[i], entries[i])), std::uint32_t(i)};
    for (const int shift : {0, 16}) {
        std::vector<std::uint32_t> start(1u << 16, 0);
        for (const Hashed& h : order) ++start[(h.hash >> shift) & 0xFFFF];
        std::uint32_t sum = 0;
        for (std::uint32_t& s : start) sum += std::exchange(s, sum);
        for (const Hashed& h : order) scratch[start[(h.hash >> shift) & 0xFFFF]++] = h;
        order.swap(scratch);
    }
    std::vector<DuplicateSphere> duplicates;
    std::vector<Keyed> run;
    for (std::size_t first = 0; first < order.size();) {
        std::size_t next = first + 1;
        while (next < order.size() && order[next].hash == order[first].hash) ++next;
        if (next - first > 1) {
            run.clear();
            for (std::size_t i = first; i < next; ++i)
                run.push_back(keyedOf(spheres[order[i].index], entries[order[i].index]));
            appendDuplicates(run, duplicates);
        }
        first = next;
    }
    std::sort(duplicates.begin(), duplicates.end(),
              [](const DuplicateSphere& a, const DuplicateSphere& b) { return a.entry < b.entry; });
    return duplicates;
}

}  // namespace rt
