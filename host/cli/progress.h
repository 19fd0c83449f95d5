// Render progress on stderr, fed by the tiled dispatch's onProgress: a bar
// redrawn in place on a terminal, an occasional plain line otherwise, nothing
// for renders shorter than kProgressDelaySeconds or under --quiet. For a bar
// the kernel counts its finished invocations and the renderer reads the count
// every 2 ms while it waits for a tile (progressCountsWithinTiles), so the bar
// moves a percent at a time through tiles of any size; otherwise it reports
// after each tile and every 0.1 s, so the clock and ETA keep moving.
#pragma once

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>

namespace rt {

constexpr double kProgressDelaySeconds = 0.5;   // quick renders stay silent
constexpr double kBarRedrawSeconds = 0.1;       // the clock's redraw rate (each new percent is drawn at once)
constexpr double kPlainLineSeconds = 10.0;      // log lines stay rare

struct Progress {
    enum class Mode { Silent, Bar, Lines } mode = Mode::Silent;
    std::FILE* out = stderr;
    std::chrono::steady_clock::time_point start, lastShown;
    bool shown = false;
    int shownPercent = -1;  // the bar's last percentage
};

// Bar when stderr is a terminal, plain lines when not, silent when quiet.
// The bar is redrawn for every new whole percent and, for the clock, at most
// every kBarRedrawSeconds otherwise.
Progress startProgress(bool quiet);
void updateProgress(Progress& progress, double fraction);
// Whether the display wants progress from within a tile: the bar does; plain
// lines are rare enough that tile ends do.
bool progressCountsWithinTiles(const Progress& progress);
// Ends a drawn bar's line so later output starts on a fresh one.
void finishProgress(Progress& progress);

// Remaining time by linear extrapolation: elapsed * (1 - f) / f; none before any progress.
std::optional<double> etaSeconds(double fraction, double elapsedSeconds);
// "1.5s", "2m05s", "1h02m".
std::string formatDuration(double seconds);
// "[##########          ]  50%  elapsed 2.0s  ETA 2.0s" with `barWidth` cells.
std::string progressBarText(double fraction, double elapsedSeconds, int barWidth);
// "progress  50%, elapsed 2.0s, ETA 2.0s"
std::string progressLineText(double fraction, double elapsedSeconds);

}  // namespace rt
