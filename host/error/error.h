// The host's one error convention: a function that can fail throws an
// rt::Error whose kind says when the problem was found, and main turns the
// kind into the exit code in one place (main.cpp, exitCodeOf). Each layer
// throws its own subclass (SceneError, ImageError, VulkanError, ...) so that
// messages keep their layer's form ("FILE: JSON.path: message", "PATH:
// strerror", "vkCall failed: RESULT"), but none decides an exit code.
#pragma once

#include <stdexcept>
#include <string>

namespace rt {

enum class ErrorKind {
    Input,      // found before rendering: usage, scene, output path, device choice, memory (exit 2)
    Failure,    // during or after rendering: device, driver, memory, a write (exit 1)
    Cancelled,  // a stop signal ended the render between tiles (exit 128 + the signal)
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

}  // namespace rt
