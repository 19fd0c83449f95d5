// The streamed objects of a scene (scene_loader.cpp) validated on a second
// thread while the first goes on reading the JSON: a two-stage pipeline, the
// reader building each object's small tree, the worker running the section
// parser over the trees in file order. A mesh object, which reads files
// through the calling thread's read scope, waits for the worker to drain and
// is parsed on the calling thread. Entries are handed over in batches, so
// the threads meet once per batch, not once per object.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

#include "json_document.h"
#include "scene_sections.h"

namespace rt {

class ObjectPipeline {
public:
    explicit ObjectPipeline(ObjectParser& parser);
    ~ObjectPipeline();  // waits for the worker
    ObjectPipeline(const ObjectPipeline&) = delete;
    ObjectPipeline& operator=(const ObjectPipeline&) = delete;

    // Entry `index` of "objects", in order.
    void push(Json entry, std::size_t index);
    // Waits until every entry pushed is parsed; returns the first one's
    // error (a SceneError, or any other exception), if any.
    std::exception_ptr finish();

private:
    using Batch = std::vector<std::pair<Json, std::size_t>>;
    void parseOne(const Json& entry, std::size_t index);
    void handOver();
    void drain();
    void work();

    ObjectParser& parser_;
    std::exception_ptr error_;  // the first; no entry after it is parsed
    Batch filling_;
    std::mutex mutex_;
    std::condition_variable changed_;
    std::vector<Batch> queued_;
    bool busy_ = false, stopping_ = false;
    std::thread worker_;
};

}  // namespace rt
