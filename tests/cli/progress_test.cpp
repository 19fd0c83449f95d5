// Progress text: ETA from the measured rate and the bar's layout; the bar
// itself, redrawn by its clock and erased to the end of the line, through a
// pseudo-terminal in CliCommands.TerminalBar*.
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "buffer_plan.h"
#include "progress.h"

namespace rt {
namespace {

TEST(Progress, EtaComesFromTheRateMeasuredSinceTheFirstReport) {
    // Progress from 0 at 1 s to a quarter at 3 s: three quarters remain at
    // an eighth per second, 6 s.
    EXPECT_DOUBLE_EQ(*etaSeconds(0.25, 3.0, 0.0, 1.0), 6.0);
    EXPECT_DOUBLE_EQ(*etaSeconds(1.0, 5.0, 0.0, 1.0), 0.0);
    EXPECT_FALSE(etaSeconds(0.0, 1.0, 0.0, 0.5).has_value());
    EXPECT_FALSE(etaSeconds(0.3, 1.0, 0.3, 0.5).has_value());  // no progress since the first report
}

// A uniform render: 2 s of set-up (device, pipeline) before the first tile,
// then 10 s at a constant rate. After 10 % the truth is 9 s; an ETA that
// counted the set-up as rendering time would say 27 s.
TEST(Progress, EtaAfterATenthOfAUniformRenderIsWithinAQuarterOfTheTruth) {
    const double setup = 2.0, render = 10.0;
    for (double done : {0.1, 0.25, 0.5, 0.9}) {
        const double elapsed = setup + done * render, truth = (1.0 - done) * render;
        EXPECT_NEAR(*etaSeconds(done, elapsed, 0.0, setup), truth, 0.25 * truth) << done;
    }
}

TEST(Progress, DurationsReadLikeAClock) {
    EXPECT_EQ(formatDuration(1.25), "1.2s");
    EXPECT_EQ(formatDuration(125.0), "2m05s");
    EXPECT_EQ(formatDuration(3720.0), "1h02m");
}

TEST(Progress, BarFillsInProportion) {
    EXPECT_EQ(progressBarText(0.5, 2.0, "ETA 2.0s", 10), "[#####     ]  50%  elapsed 2.0s  ETA 2.0s");
    EXPECT_EQ(progressBarText(1.0, 3.0, "encoding", 4), "[####] 100%  elapsed 3.0s  encoding");
    EXPECT_EQ(progressBarText(0.0, 0.6, "ETA ?", 4), "[    ]   0%  elapsed 0.6s  ETA ?");
}

TEST(Progress, PhasesAfterRenderingAreNamed) {
    EXPECT_STREQ(phaseName(RenderPhase::ReadingBack), "reading back");
    EXPECT_STREQ(phaseName(RenderPhase::Encoding), "encoding");
    EXPECT_STREQ(phaseName(RenderPhase::Writing), "writing");
}

TEST(Progress, PlainLineHasNoControlCharacters) {
    EXPECT_EQ(progressLineText(0.75, 3.0, "ETA 1.0s"), "progress  75%, elapsed 3.0s, ETA 1.0s");
}

// A bar takes its progress from within tiles, plain lines from tile ends;
// neither changes the tiles: 1080p stays four.
TEST(Progress, OnlyTheBarCountsWithinTilesAndNeitherCutsMoreTiles) {
    std::FILE* out = std::tmpfile();
    ASSERT_NE(out, nullptr);
    EXPECT_TRUE(ProgressDisplay(ProgressDisplay::Mode::Bar, out).countsWithinTiles());
    EXPECT_FALSE(ProgressDisplay(ProgressDisplay::Mode::Lines, out).countsWithinTiles());
    std::fclose(out);
    GpuScene scene;
    EXPECT_EQ(planBuffers(scene, 1920, 1080, 0, kUnlimitedDevice).tileCount, 4u);
}

}  // namespace
}  // namespace rt
