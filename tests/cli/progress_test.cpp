// Progress text: ETA by linear extrapolation and the bar's layout; the bar's
// steps (tiles of at most 2 % of the rows) and when it is redrawn.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "buffer_plan.h"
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

// A bar takes its progress from within tiles, plain lines from tile ends;
// neither changes the tiles: 1080p stays four.
TEST(Progress, OnlyTheBarCountsWithinTilesAndNeitherCutsMoreTiles) {
    Progress bar, lines;
    bar.mode = Progress::Mode::Bar;
    lines.mode = Progress::Mode::Lines;
    EXPECT_TRUE(progressCountsWithinTiles(bar));
    EXPECT_FALSE(progressCountsWithinTiles(lines));
    GpuScene scene;
    EXPECT_EQ(planBuffers(scene, 1920, 1080, 0, kUnlimitedDevice).tileCount, 4u);
}

// What a bar wrote to its stream so far.
std::string drawn(std::FILE* out) {
    std::fflush(out);
    std::string text(size_t(std::ftell(out)), '\0');
    std::rewind(out);
    text.resize(std::fread(text.data(), 1, text.size(), out));
    return text;
}

size_t redraws(std::FILE* out) {
    std::string text = drawn(out);
    return size_t(std::count(text.begin(), text.end(), '\r'));
}

TEST(Progress, BarDrawsEveryNewPercentAndTheClockBetweenThem) {
    std::FILE* out = std::tmpfile();
    ASSERT_NE(out, nullptr);
    Progress p;
    p.mode = Progress::Mode::Bar;
    p.out = out;
    p.start = p.lastShown = std::chrono::steady_clock::now() - std::chrono::seconds(1);  // past the delay
    updateProgress(p, 0.10);
    EXPECT_EQ(redraws(out), 1u);
    updateProgress(p, 0.12);  // a new percent at once, however soon
    EXPECT_EQ(redraws(out), 2u);
    updateProgress(p, 0.125);  // the same percent within kBarRedrawSeconds: no redraw
    EXPECT_EQ(redraws(out), 2u);
    p.lastShown -= std::chrono::milliseconds(int(kBarRedrawSeconds * 1000) + 50);
    updateProgress(p, 0.125);  // the same percent later: the clock moved, so redraw
    EXPECT_EQ(redraws(out), 3u);
    updateProgress(p, 1.0);
    EXPECT_NE(drawn(out).find("100%"), std::string::npos) << drawn(out);
    std::fclose(out);
}

}  // namespace
}  // namespace rt
