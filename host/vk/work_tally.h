// How much of one render pass is done, readable from any thread. lavapipe runs
// a dispatch inside vkQueueSubmit, so the render thread is blocked for a whole
// tile and cannot report from within it; a watcher thread reads the tally
// instead: the work of the tiles collected plus, for each tile in flight, the
// share of its invocations the kernel has counted as finished
// (RT_SPEC_COUNT_PROGRESS).
#pragma once

#include <cstdint>
#include <functional>
#include <mutex>
#include <stop_token>
#include <thread>

#include "buffer.h"
#include "buffer_plan.h"
#include "context.h"

namespace rt::vk {

class WorkTally {
public:
    // totalWork in the caller's unit (rows of a region, pixels of a list).
    WorkTally(const Context& ctx, double totalWork) : ctx_(ctx), totalWork_(totalWork) {}
    // A tile about to be submitted on `slot`, its counters already zeroed;
    // counters null when the kernel does not count.
    void started(uint32_t slot, const Buffer* counters, uint64_t invocations, double work);
    // The slot's tile read back: all of its work is done.
    void collected(uint32_t slot);
    double fraction() const;

private:
    struct InFlight {
        const Buffer* counters = nullptr;
        uint64_t invocations = 0;
        double work = 0;
        bool pending = false;
    };
    const Context& ctx_;
    double totalWork_;
    double done_ = 0;
    InFlight slots_[kTilesInFlight];
    mutable std::mutex mutex_;
};

// Calls report(tally.fraction()) every `interval` seconds until stopped (the
// jthread's destructor stops and joins it).
std::jthread watchWork(const WorkTally& tally, double interval, std::function<void(double)> report);

}  // namespace rt::vk
