// Spheres with exactly the same center and radius as an earlier one, found
// after parsing by a radix sort of their hashes (cache-friendly, unlike a hash
// table probed per sphere, which cost a cache miss each at a million spheres).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "scene.h"

namespace rt {

struct DuplicateSphere {
    std::uint32_t entry;       // the later sphere's index in "objects"
    std::uint32_t firstEntry;  // the first sphere equal to it
};

// entries[i] is the "objects" index of spheres[i], increasing. Equality is
// float == on center and radius (so -0 equals 0). Sorted by entry.
std::vector<DuplicateSphere> findDuplicateSpheres(std::span<const Sphere> spheres,
                                                  std::span<const std::uint32_t> entries);

}  // namespace rt
