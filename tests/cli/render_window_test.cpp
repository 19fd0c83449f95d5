// --region and --tile parsing: bands cover every row once, bad input is refused.
#include <gtest/gtest.h>

#include "render_window.h"

namespace rt {
namespace {

TEST(RenderWindow, RegionIsTakenAsWritten) {
    PixelRect r = parseRegion("3,4,10,20", 64, 48);
    EXPECT_EQ(r.x0, 3u);
    EXPECT_EQ(r.y0, 4u);
    EXPECT_EQ(r.width(), 7u);
    EXPECT_EQ(r.height(), 16u);
    EXPECT_NO_THROW(parseRegion("0,0,64,48", 64, 48));
}

TEST(RenderWindow, RegionOutsideOrEmptyOrMalformedIsRefused) {
    for (const char* text : {"0,0,65,48", "0,0,64,49", "4,0,4,8", "0,9,8,3", "1,2,3", "1,2,3,4,5", "a,0,1,1",
                             "-1,0,4,4", "1,,2,3", " 1,2,3,4"})
        EXPECT_THROW(parseRegion(text, 64, 48), InputError) << text;
}

TEST(RenderWindow, TilesPartitionTheRowsIntoNearlyEqualBands) {
    for (uint32_t height : {1u, 7u, 48u, 49u, 1080u})
        for (uint32_t n = 1; n <= std::min(height, 9u); ++n) {
            uint32_t next = 0;
            for (uint32_t i = 0; i < n; ++i) {
                PixelRect band = parseTile(std::to_string(i) + "/" + std::to_string(n), 32, height);
                EXPECT_EQ(band.y0, next) << "gap or overlap before band " << i;
                EXPECT_EQ(band.x0, 0u);
                EXPECT_EQ(band.x1, 32u);
                // floor-based splits differ by at most one row
                EXPECT_GE(band.height(), height / n);
                EXPECT_LE(band.height(), height / n + 1);
                next = band.y1;
            }
            EXPECT_EQ(next, height);
        }
}

TEST(RenderWindow, TileOutOfRangeOrMalformedIsRefused) {
    for (const char* text : {"2/2", "0/0", "0/49", "1", "1/2/3", "-1/2", "x/2"})
        EXPECT_THROW(parseTile(text, 32, 48), InputError) << text;
}

}  // namespace
}  // namespace rt
