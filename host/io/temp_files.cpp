#include "temp_files.h"

#include <unistd.h>

#include <atomic>
#include <cstring>

namespace rt {
namespace {

// A slot is claimed (Free -> Writing) by one thread, filled, then published
// (Ready); the handler reads only Ready slots, so it never sees half a path.
enum SlotState : int { Free, Writing, Ready };

struct Slot {
    std::atomic<int> state{Free};
    char path[kMaxTempPathBytes];
};
static_assert(std::atomic<int>::is_always_lock_free, "signal handlers may only touch lock-free atomics");

Slot gSlots[kMaxTempFiles];
std::atomic<int> gCommitting{0};

int claimSlot(const char* path) {
    size_t length = std::strlen(path);
    if (length >= kMaxTempPathBytes) return -1;
    for (size_t i = 0; i < kMaxTempFiles; ++i) {
        int expected = Free;
        if (!gSlots[i].state.compare_exchange_strong(expected, Writing)) continue;
        std::memcpy(gSlots[i].path, path, length + 1);
        gSlots[i].state.store(Ready);
        return int(i);
    }
    return -1;
}

void releaseSlot(int slot) {
    if (slot >= 0) gSlots[slot].state.store(Free);
}

}  // namespace

void unlinkTempFiles() {
    for (Slot& s : gSlots)
        if (s.state.load() == Ready) ::unlink(s.path);
}

bool committing() { return gCommitting.load() > 0; }
CommitSection::CommitSection() { gCommitting.fetch_add(1); }
CommitSection::~CommitSection() { gCommitting.fetch_sub(1); }

TempFileRegistration::TempFileRegistration(const char* path) : slot_(claimSlot(path)) {}
TempFileRegistration::~TempFileRegistration() { releaseSlot(slot_); }
TempFileRegistration::TempFileRegistration(TempFileRegistration&& other) noexcept : slot_(other.slot_) {
    other.slot_ = -1;
}

}  // namespace rt
