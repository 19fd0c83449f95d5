// Progress text: ETA by linear extrapolation and the bar's layout.
#include <gtest/gtest.h>

#include "progress.h"

namespace rt {
namespace {

TEST(Progress, EtaExtrapolatesLinearly) {
    // A quarter done in 2 s: three quarters remain at the same rate, 6 s.
    EXPECT_DOUBLE_EQ(*etaSeconds(0.25, 2.0), 6.0);
    EXPECT_DOUBLE_EQ(*etaSeconds(1.0, 5.0), 0.0);
    EXPECT_FALSE(etaSeconds(0.0, 1.0).has_value());
}

TEST(Progress, DurationsReadLikeAClock) {
    EXPECT_EQ(formatDuration(1.25), "1.2s");
    EXPECT_EQ(formatDuration(125.0), "2m05s");
    EXPECT_EQ(formatDuration(3720.0), "1h02m");
}

TEST(Progress, BarFillsInProportion) {
    EXPECT_EQ(progressBarText(0.5, 2.0, 10), "[#####     ]  50%  elapsed 2.0s  ETA 2.0s");
    EXPECT_EQ(progressBarText(1.0, 3.0, 4), "[####] 100%  elapsed 3.0s  ETA 0.0s");
    EXPECT_EQ(progressBarText(0.0, 0.6, 4), "[    ]   0%  elapsed 0.6s  ETA ?");
}

TEST(Progress, PlainLineHasNoControlCharacters) {
    EXPECT_EQ(progressLineText(0.75, 3.0), "progress  75%, elapsed 3.0s, ETA 1.0s");
}

}  // namespace
}  // namespace rt
