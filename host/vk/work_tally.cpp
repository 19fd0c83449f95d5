#include "work_tally.h"

#include <algorithm>
#include <chrono>
#include <condition_variable>

#include "host_device.h"

namespace rt::vk {

void WorkTally::started(uint32_t slot, const Buffer* counters, uint64_t invocations, double work) {
    std::lock_guard lock(mutex_);
    slots_[slot] = InFlight{counters, invocations, work, true};
}

void WorkTally::collected(uint32_t slot) {
    std::lock_guard lock(mutex_);
    if (!slots_[slot].pending) return;
    done_ += slots_[slot].work;
    slots_[slot].pending = false;
}

double WorkTally::fraction() const {
    std::lock_guard lock(mutex_);
    double work = done_;
    for (const InFlight& s : slots_) {
        if (!s.pending || !s.counters) continue;
        // Read while the device writes it: only a display's hint.
        invalidateForHost(ctx_, *s.counters);
        const auto* counters = static_cast<const volatile gpu::RayCounters*>(s.counters->mapped);
        work += std::min(1.0, double(counters->finished) / double(s.invocations)) * s.work;
    }
    return std::min(1.0, work / totalWork_);
}

std::jthread watchWork(const WorkTally& tally, double interval, std::function<void(double)> report) {
    return std::jthread([&tally, interval, report = std::move(report)](std::stop_token stop) {
        std::mutex mutex;
        std::condition_variable_any wake;
        std::unique_lock lock(mutex);
        const auto period = std::chrono::duration<double>(interval);
        // wait_for returns early only when stopped (the predicate never holds).
        while (!wake.wait_for(lock, stop, period, [] { return false; }) && !stop.stop_requested())
            report(tally.fraction());
    });
}

}  // namespace rt::vk
