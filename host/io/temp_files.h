// Temporary files this process has created and not yet renamed or removed,
// kept where a signal handler can reach them: a fixed-size static table of C
// strings, so that a second Ctrl-C, which ends the process at once, can still
// unlink them (unlink is async-signal-safe; new, std::string and locks are not).
#pragma once

#include <cstddef>

namespace rt {

constexpr size_t kMaxTempFiles = 16;      // files one render writes at once: colour + AOV sidecars, stats
constexpr size_t kMaxTempPathBytes = 4096;  // PATH_MAX, terminating NUL included

// Unlinks every registered file. Async-signal-safe.
void unlinkTempFiles();

// A path registered for the object's lifetime: a writer makes one before
// creating each temporary file and drops it once the file was renamed into
// place or removed. When the table is full or the path too long nothing is
// registered, and a signal then leaves that file.
class TempFileRegistration {
public:
    explicit TempFileRegistration(const char* path);
    ~TempFileRegistration();
    TempFileRegistration(TempFileRegistration&& other) noexcept;
    TempFileRegistration(const TempFileRegistration&) = delete;
    TempFileRegistration& operator=(const TempFileRegistration&) = delete;
    TempFileRegistration& operator=(TempFileRegistration&&) = delete;

private:
    int slot_ = -1;
};

// While a writer renames a set of files into place, a second stop signal must
// not end the process with the set half committed: the handler asks
// committing() and, while it holds, leaves the ending to the writer, whose
// remaining work is a few renames. Async-signal-safe.
bool committing();

// Marks the writer's commit for the object's lifetime (they may nest).
class CommitSection {
public:
    CommitSection();
    ~CommitSection();
    CommitSection(const CommitSection&) = delete;
    CommitSection& operator=(const CommitSection&) = delete;
};

}  // namespace rt
