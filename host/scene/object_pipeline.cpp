#include "object_pipeline.h"

#include <string_view>

namespace rt {
namespace {

// Large enough that handing over costs nothing next to parsing; small enough
// that the trees in flight stay a few MB.
constexpr std::size_t kBatchEntries = 4096;
// At most this many batches wait, so a reader faster than the worker does
// not hold the whole array as trees.
constexpr std::size_t kMaxQueuedBatches = 4;

bool isMesh(const Json& entry) {
    if (!entry.is_object()) return false;
    const auto type = entry.find("type");
    return type != entry.end() && type->is_string() && type->get_ref<const std::string&>() == "mesh";
}

}  // namespace

ObjectPipeline::ObjectPipeline(ObjectParser& parser) : parser_(parser) {
    filling_.reserve(kBatchEntries);
    if (std::thread::hardware_concurrency() > 1) worker_ = std::thread(&ObjectPipeline::work, this);
}

ObjectPipeline::~ObjectPipeline() {
    if (!worker_.joinable()) return;
    {
        const std::lock_guard lock(mutex_);
        stopping_ = true;
    }
    changed_.notify_all();
    worker_.join();
}

void ObjectPipeline::parseOne(const Json& entry, std::size_t index) {
    if (error_) return;
    try {
        parser_.parse(entry, index);
    } catch (...) {
        error_ = std::current_exception();
    }
}

void ObjectPipeline::push(Json entry, std::size_t index) {
    if (!worker_.joinable()) return parseOne(entry, index);
    if (isMesh(entry)) {
        drain();
        return parseOne(entry, index);
    }
    filling_.emplace_back(std::move(entry), index);
    if (filling_.size() == kBatchEntries) handOver();
}

void ObjectPipeline::handOver() {
    if (filling_.empty()) return;
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return queued_.size() < kMaxQueuedBatches; });
    queued_.push_back(std::move(filling_));
    filling_ = Batch();
    filling_.reserve(kBatchEntries);
    lock.unlock();
    changed_.notify_all();
}

void ObjectPipeline::drain() {
    handOver();
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return queued_.empty() && !busy_; });
}

std::exception_ptr ObjectPipeline::finish() {
    if (worker_.joinable()) drain();
    return error_;
}

void ObjectPipeline::work() {
    for (;;) {
        Batch batch;
        {
            std::unique_lock lock(mutex_);
            changed_.wait(lock, [&] { return stopping_ || !queued_.empty(); });
            if (queued_.empty()) return;
            batch = std::move(queued_.front());
            queued_.erase(queued_.begin());
            busy_ = true;
        }
        changed_.notify_all();
        for (const auto& [entry, index] : batch) parseOne(entry, index);
        batch.clear();  // the trees are freed on this thread, outside the lock
        {
            const std::lock_guard lock(mutex_);
            busy_ = false;
        }
        changed_.notify_all();
    }
}

}  // namespace rt
