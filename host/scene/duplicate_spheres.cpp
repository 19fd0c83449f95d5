#include "duplicate_spheres.h"

#include <algorithm>
#include <array>

namespace rt {

std::vector<DuplicateSphere> findDuplicateSpheres(std::span<const Sphere> spheres,
                                                  std::span<const std::uint32_t> entries) {
    struct Keyed {
        std::array<float, 4> key;  // center, radius; + 0.0f turned -0 into 0
        std::uint32_t entry;
    };
    std::vector<Keyed> keyed(spheres.size());
    for (std::size_t i = 0; i < spheres.size(); ++i) {
        const Sphere& s = spheres[i];
        keyed[i] = {{s.center.x + 0.0f, s.center.y + 0.0f, s.center.z + 0.0f, s.radius + 0.0f}, entries[i]};
    }
    // Ties in the key are ordered by entry, so each run of equal spheres starts with the first one.
    std::sort(keyed.begin(), keyed.end(),
              [](const Keyed& a, const Keyed& b) { return a.key != b.key ? a.key < b.key : a.entry < b.entry; });
    std::vector<DuplicateSphere> duplicates;
    for (std::size_t run = 0; run < keyed.size();) {
        std::size_t next = run + 1;
        for (; next < keyed.size() && keyed[next].key == keyed[run].key; ++next)
            duplicates.push_back({keyed[next].entry, keyed[run].entry});
        run = next;
    }
    std::sort(duplicates.begin(), duplicates.end(),
              [](const DuplicateSphere& a, const DuplicateSphere& b) { return a.entry < b.entry; });
    return duplicates;
}

}  // namespace rt
