#include "progress.h"

#include <algorithm>
#include <cmath>

#include <unistd.h>

namespace rt {
namespace {

using Clock = std::chrono::steady_clock;
double secondsBetween(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

int wholePercent(double fraction) { return int(std::floor(std::clamp(fraction, 0.0, 1.0) * 100.0)); }

std::string percentText(double fraction) {
    char buf[8];
    std::snprintf(buf, sizeof buf, "%3d%%", wholePercent(fraction));
    return buf;
}

std::string etaText(double fraction, double elapsed) {
    std::optional<double> eta = etaSeconds(fraction, elapsed);
    return eta ? formatDuration(*eta) : "?";
}

}  // namespace

Progress startProgress(bool quiet) {
    Progress p;
    p.mode = quiet ? Progress::Mode::Silent : ::isatty(STDERR_FILENO) ? Progress::Mode::Bar : Progress::Mode::Lines;
    p.start = p.lastShown = Clock::now();
    return p;
}

void updateProgress(Progress& p, double fraction) {
    if (p.mode == Progress::Mode::Silent) return;
    Clock::time_point now = Clock::now();
    double elapsed = secondsBetween(p.start, now);
    if (elapsed < kProgressDelaySeconds) return;
    double sinceShown = secondsBetween(p.lastShown, now);
    if (p.mode == Progress::Mode::Bar) {
        const bool newPercent = wholePercent(fraction) != p.shownPercent;
        if (p.shown && sinceShown < kBarRedrawSeconds && !newPercent) return;
        std::fprintf(p.out, "\r%s", progressBarText(fraction, elapsed, 30).c_str());
        p.shownPercent = wholePercent(fraction);
    } else {
        if (sinceShown < kPlainLineSeconds || fraction >= 1.0) return;
        std::fprintf(p.out, "%s\n", progressLineText(fraction, elapsed).c_str());
    }
    std::fflush(p.out);
    p.shown = true;
    p.lastShown = now;
}

bool progressCountsWithinTiles(const Progress& p) { return p.mode == Progress::Mode::Bar; }

void finishProgress(Progress& p) {
    if (p.mode == Progress::Mode::Bar && p.shown) std::fputc('\n', p.out);
    p.shown = false;
}

std::optional<double> etaSeconds(double fraction, double elapsed) {
    if (!(fraction > 0.0)) return std::nullopt;
    return elapsed * (1.0 - std::min(fraction, 1.0)) / fraction;
}

std::string formatDuration(double seconds) {
    char buf[32];
    if (seconds < 60.0) {
        std::snprintf(buf, sizeof buf, "%.1fs", seconds);
    } else if (seconds < 3600.0) {
        long s = std::lround(seconds);
        std::snprintf(buf, sizeof buf, "%ldm%02lds", s / 60, s % 60);
    } else {
        long m = std::lround(seconds / 60.0);
        std::snprintf(buf, sizeof buf, "%ldh%02ldm", m / 60, m % 60);
    }
    return buf;
}

std::string progressBarText(double fraction, double elapsed, int barWidth) {
    int filled = int(std::floor(std::clamp(fraction, 0.0, 1.0) * barWidth));
    // Appends rather than operator+ chains, which trip GCC 12's false -Wrestrict (GCC bug 105329).
    std::string text = "[";
    text.append(size_t(filled), '#').append(size_t(barWidth - filled), ' ').append("] ");
    text += percentText(fraction);
    text += "  elapsed " + formatDuration(elapsed);
    text += "  ETA " + etaText(fraction, elapsed);
    return text;
}

std::string progressLineText(double fraction, double elapsed) {
    return "progress " + percentText(fraction) + ", elapsed " + formatDuration(elapsed) + ", ETA " +
           etaText(fraction, elapsed);
}

}  // namespace rt
