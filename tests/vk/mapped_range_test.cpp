// Flush ranges on memory without HOST_COHERENT: Vulkan requires offset and
// size to be multiples of nonCoherentAtomSize, or the range to reach the end
// of the allocation (VK_WHOLE_SIZE); the range must still cover every byte written.
#include <gtest/gtest.h>

#include "buffer.h"

namespace rt::vk {
namespace {

TEST(MappedRange, RoundsOutToTheAtomAndCoversTheWrite) {
    MappedRange r = atomAlignedRange(100, 16, 64, 4096);  // bytes [100, 116)
    EXPECT_EQ(r.offset, 64u);
    EXPECT_EQ(r.size, 64u);  // [64, 128)
    r = atomAlignedRange(0, 16, 256, 4096);  // a 16-byte counter reset
    EXPECT_EQ(r.offset, 0u);
    EXPECT_EQ(r.size, 256u);
    r = atomAlignedRange(64, 128, 64, 4096);  // already aligned: unchanged
    EXPECT_EQ(r.offset, 64u);
    EXPECT_EQ(r.size, 128u);
}

TEST(MappedRange, ReachingTheAllocationsEndIsTheWholeSize) {
    // 144 bytes in a 144-byte allocation with a 256-byte atom: rounding up would pass the end.
    MappedRange r = atomAlignedRange(0, 144, 256, 144);
    EXPECT_EQ(r.offset, 0u);
    EXPECT_EQ(r.size, VK_WHOLE_SIZE);
    r = atomAlignedRange(300, 100, 128, 512);  // [256, 512) is exactly the end
    EXPECT_EQ(r.offset, 256u);
    EXPECT_EQ(r.size, VK_WHOLE_SIZE);
}

TEST(MappedRange, AnAtomOfOneChangesNothing) {
    MappedRange r = atomAlignedRange(7, 9, 1, 100);
    EXPECT_EQ(r.offset, 7u);
    EXPECT_EQ(r.size, 9u);
}

}  // namespace
}  // namespace rt::vk
