#include "progress.h"

#include <algorithm>
#include <cmath>
#include <condition_variable>

#include <unistd.h>

namespace rt {
namespace {

double secondsBetween(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
    return std::chrono::duration<double>(b - a).count();
}

int wholePercent(double fraction) { return int(std::floor(std::clamp(fraction, 0.0, 1.0) * 100.0)); }

std::string percentText(double fraction) {
    char buf[8];
    std::snprintf(buf, sizeof buf, "%3d%%", wholePercent(fraction));
    return buf;
}

}  // namespace

const char* phaseName(RenderPhase phase) {
    switch (phase) {
        case RenderPhase::Rendering: return "rendering";
        case RenderPhase::ReadingBack: return "reading back";
        case RenderPhase::Encoding: return "encoding";
        case RenderPhase::Writing: return "writing";
    }
    return "";
}

std::optional<double> etaSeconds(double fraction, double elapsed, double startFraction, double startSeconds) {
    const double gained = std::min(fraction, 1.0) - startFraction, took = elapsed - startSeconds;
    if (!(gained > 0.0) || !(took > 0.0)) return std::nullopt;
    return (1.0 - std::min(fraction, 1.0)) * took / gained;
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

std::string progressBarText(double fraction, double elapsed, const std::string& eta, int barCells) {
    int filled = int(std::floor(std::clamp(fraction, 0.0, 1.0) * barCells));
    // Appends rather than operator+ chains, which trip GCC 12's false -Wrestrict (GCC bug 105329).
    std::string text = "[";
    text.append(size_t(filled), '#').append(size_t(barCells - filled), ' ').append("] ");
    text += percentText(fraction);
    text += "  elapsed " + formatDuration(elapsed);
    text += "  " + eta;
    return text;
}

std::string progressLineText(double fraction, double elapsed, const std::string& eta) {
    return "progress " + percentText(fraction) + ", elapsed " + formatDuration(elapsed) + ", " + eta;
}

ProgressDisplay::Mode ProgressDisplay::modeFor(bool quiet) {
    return quiet ? Mode::Silent : ::isatty(STDERR_FILENO) ? Mode::Bar : Mode::Lines;
}

ProgressDisplay::ProgressDisplay(Mode mode, std::FILE* out) : mode_(mode), out_(out) {
    if (mode_ == Mode::Silent) return;
    clock_ = std::jthread([this](std::stop_token stop) {
        std::unique_lock lock(mutex_);
        std::condition_variable_any tick;
        const auto period = std::chrono::duration<double>(kBarRedrawSeconds);
        // wait_for returns early only when stopped (the predicate never holds).
        while (!tick.wait_for(lock, stop, period, [] { return false; }) && !stop.stop_requested())
            drawLocked(Clock::now());
    });
}

ProgressDisplay::~ProgressDisplay() { finish(); }

void ProgressDisplay::update(double fraction) {
    if (mode_ == Mode::Silent) return;
    std::lock_guard lock(mutex_);
    const Clock::time_point now = Clock::now();
    if (!rateStart_) rateStart_.emplace(fraction, secondsBetween(start_, now));
    fraction_ = std::max(fraction_, std::min(fraction, 1.0));
    if (fraction_ >= 1.0 && phase_ == RenderPhase::Rendering) phase_ = RenderPhase::ReadingBack;
    if (mode_ == Mode::Bar && wholePercent(fraction_) != shownPercent_) drawLocked(now);
}

void ProgressDisplay::setPhase(RenderPhase phase) {
    if (mode_ == Mode::Silent) return;
    std::lock_guard lock(mutex_);
    phase_ = phase;
    if (phase != RenderPhase::Rendering) fraction_ = 1.0;
    if (mode_ == Mode::Bar) drawLocked(Clock::now());
}

void ProgressDisplay::finish() {
    if (clock_.joinable()) {
        clock_.request_stop();
        clock_.join();
    }
    std::lock_guard lock(mutex_);
    if (mode_ == Mode::Bar && shown_) std::fputc('\n', out_);
    shown_ = false;
    std::fflush(out_);
}

std::string ProgressDisplay::etaLocked(double elapsed) const {
    if (phase_ != RenderPhase::Rendering) return phaseName(phase_);
    std::optional<double> eta =
        rateStart_ ? etaSeconds(fraction_, elapsed, rateStart_->first, rateStart_->second) : std::nullopt;
    return "ETA " + (eta ? formatDuration(*eta) : std::string("?"));
}

void ProgressDisplay::drawLocked(Clock::time_point now) {
    const double elapsed = secondsBetween(start_, now);
    if (elapsed < kProgressDelaySeconds) return;
    if (mode_ == Mode::Bar) {
        std::fprintf(out_, "\r%s%s", progressBarText(fraction_, elapsed, etaLocked(elapsed), kBarCells).c_str(),
                     kEraseToEndOfLine);
        shownPercent_ = wholePercent(fraction_);
    } else {
        if (secondsBetween(lastShown_, now) < kPlainLineSeconds || phase_ != RenderPhase::Rendering) return;
        std::fprintf(out_, "%s\n", progressLineText(fraction_, elapsed, etaLocked(elapsed)).c_str());
    }
    std::fflush(out_);
    shown_ = true;
    lastShown_ = now;
}

}  // namespace rt
