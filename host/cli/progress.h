// Render progress on stderr, fed by the tiled dispatch's onProgress (from the
// render thread or its watcher) and by the phases that follow the render: a
// bar redrawn in place on a terminal, an occasional plain line otherwise,
// nothing for renders shorter than kProgressDelaySeconds or under --quiet.
// A clock thread redraws the bar every kBarRedrawSeconds whatever the renderer
// is doing, so elapsed time and ETA keep moving through long tiles, pipeline
// builds and writing; each new whole percent is drawn at once. For a bar the
// kernel counts its finished invocations (countsWithinTiles), so the bar moves
// a percent at a time through tiles of any size.
#pragma once

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

namespace rt {

constexpr double kProgressDelaySeconds = 0.5;   // quick renders stay silent
constexpr double kBarRedrawSeconds = 0.1;       // the clock's redraw rate (each new percent is drawn at once)
constexpr double kPlainLineSeconds = 10.0;      // log lines stay rare
constexpr int kBarCells = 30;
// Ends every redraw: erases whatever of the previous, longer text is left on the line.
constexpr const char* kEraseToEndOfLine = "\x1b[K";

// What the display shows instead of an ETA once the tiles are done.
enum class RenderPhase { Rendering, ReadingBack, Encoding, Writing };
const char* phaseName(RenderPhase phase);  // "reading back", "encoding", "writing"

// Remaining time at the measured rate: the progress made since the first
// report (startFraction at startSeconds), over the time it took; none before
// any progress since then. Set-up before the first report (device, pipeline)
// does not count against the rate.
std::optional<double> etaSeconds(double fraction, double elapsedSeconds, double startFraction, double startSeconds);
// "1.5s", "2m05s", "1h02m".
std::string formatDuration(double seconds);
// "[##########          ]  50%  elapsed 2.0s  ETA 2.0s" with `barCells` cells;
// the last field is the phase once rendering is over.
std::string progressBarText(double fraction, double elapsedSeconds, const std::string& eta, int barCells);
// "progress  50%, elapsed 2.0s, ETA 2.0s"
std::string progressLineText(double fraction, double elapsedSeconds, const std::string& eta);

class ProgressDisplay {
public:
    enum class Mode { Silent, Bar, Lines };
    // Bar when stderr is a terminal, plain lines when not, silent when quiet.
    static Mode modeFor(bool quiet);
    explicit ProgressDisplay(Mode mode, std::FILE* out = stderr);
    ~ProgressDisplay();  // finish()
    ProgressDisplay(const ProgressDisplay&) = delete;
    ProgressDisplay& operator=(const ProgressDisplay&) = delete;

    // The fraction of the render done; thread-safe; never moves back.
    void update(double fraction);
    void setPhase(RenderPhase phase);
    // Stops the clock and ends a drawn bar's line, so later output starts on a fresh one.
    void finish();
    // Whether the display wants progress from within a tile: the bar does;
    // plain lines are rare enough that tile ends do.
    bool countsWithinTiles() const { return countsWithinTiles(mode_); }
    static bool countsWithinTiles(Mode mode) { return mode == Mode::Bar; }

private:
    using Clock = std::chrono::steady_clock;
    void drawLocked(Clock::time_point now);
    std::string etaLocked(double elapsed) const;

    const Mode mode_;
    std::FILE* const out_;
    const Clock::time_point start_ = Clock::now();
    std::mutex mutex_;
    double fraction_ = 0;
    std::optional<std::pair<double, double>> rateStart_;  // (fraction, seconds) of the first report
    RenderPhase phase_ = RenderPhase::Rendering;
    Clock::time_point lastShown_ = start_;
    bool shown_ = false;
    int shownPercent_ = -1;
    std::jthread clock_;
};

}  // namespace rt
