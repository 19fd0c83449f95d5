// The host's one error convention: a function that can fail throws an
// rt::Error whose kind says when the problem was found, and exitCodeOf below
// turns the kind into the exit code (the table is docs/cli.md's "Exit
// codes"). Each layer throws its own subclass (SceneError, ImageError,
// FileError, VulkanError, ...) so that messages keep their layer's form
// ("FILE: JSON.path: message", "PATH: strerror", "vkCall failed: RESULT"), but
// none decides an exit code. Nothing in host/ throws any other type, except
// std::bad_alloc for memory.
#pragma once

#include <stdexcept>
#include <string>

namespace rt {

enum class ErrorKind {
    Input,      // found before rendering: usage, scene, output path, device choice, memory (exit 2)
    Failure,    // during or after rendering: device, driver, memory, a write (exit 1)
    Cancelled,  // a stop signal ended the render between tiles (exit 128 + the signal)
    Bug,        // a broken promise inside the program, whatever the input (exit 70, EX_SOFTWARE)
};

class Error : public std::runtime_error {
public:
    Error(ErrorKind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}
    ErrorKind kind() const { return kind_; }

private:
    ErrorKind kind_;
};

// A problem with what the user asked for, found before anything renders.
class InputError : public Error {
public:
    explicit InputError(const std::string& message) : Error(ErrorKind::Input, message) {}
};

// Something that went wrong while doing what was asked.
class FailureError : public Error {
public:
    explicit FailureError(const std::string& message) : Error(ErrorKind::Failure, message) {}
};

// A programmer error: a caller broke a function's precondition or a table is
// incomplete. No input can cause one; the message says what broke.
class BugError : public Error {
public:
    explicit BugError(const std::string& message) : Error(ErrorKind::Bug, message) {}
};

constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;
constexpr int kExitInput = 2;
constexpr int kExitBug = 70;  // EX_SOFTWARE of sysexits.h

// The exit code of an error of this kind; stopSignal is the signal that
// cancelled a render.
constexpr int exitCodeOf(ErrorKind kind, int stopSignal) {
    switch (kind) {
        case ErrorKind::Input: return kExitInput;
        case ErrorKind::Failure: return kExitFailure;
        case ErrorKind::Cancelled: return 128 + stopSignal;
        case ErrorKind::Bug: return kExitBug;
    }
    return kExitFailure;
}

}  // namespace rt
