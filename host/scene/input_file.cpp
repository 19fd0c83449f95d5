#include "input_file.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdlib>
#include <cstring>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace rt {

namespace {

constexpr std::size_t kChunkBytes = std::size_t(4) << 20;

struct Limit {
    std::uint64_t bytes = kDefaultMaxInputBytes;
    std::string problem;
};

Limit inputLimit() {
    Limit limit;
    const char* value = std::getenv(kMaxInputBytesVariable);
    if (value == nullptr) return limit;
    const std::string_view text(value);
    std::uint64_t bytes = 0;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), bytes);
    if (text.empty() || error != std::errc() || end != text.data() + text.size() || bytes == 0) {
        limit.problem = std::string("$") + kMaxInputBytesVariable + " is \"" + std::string(text) +
                        "\"; expected a positive whole number of bytes";
    }
    limit.bytes = bytes;
    return limit;
}

std::string limitText(std::uint64_t bytes) {
    return "the input limit of " + std::to_string(bytes) + " bytes (set $" + kMaxInputBytesVariable +
           " to change it)";
}

// Refuses what can never be a finite text file; nullopt means read it.
std::optional<std::string> refusedType(const struct stat& info, const InputKind& kind) {
    const std::string expected = "; expected " + std::string(kind.expected);
    if (S_ISDIR(info.st_mode)) return "is a directory" + expected;
    if (S_ISCHR(info.st_mode)) return "is a character device" + expected;
    if (S_ISBLK(info.st_mode)) return "is a block device" + expected;
    if (S_ISSOCK(info.st_mode)) return "is a socket" + expected;
    return std::nullopt;
}

// Reads fd to its end into input.text, chunk by chunk, stopping at the limit
// or at the first chunk with a NUL byte.
void readAll(int fd, std::uint64_t limit, std::size_t sizeHint, const std::string& readFailure, TextInput& input) {
    std::string& text = input.text;
    text.reserve(sizeHint);
    std::size_t used = 0;
    for (;;) {
        // Grows only when full, so a regular file is read into the one buffer sized for it.
        if (used == text.size()) text.resize(std::max(text.capacity(), used + kChunkBytes));
        const ssize_t got = ::read(fd, text.data() + used, text.size() - used);
        if (got < 0) {
            if (errno == EINTR) continue;
            input.problem = readFailure + std::strerror(errno);
            break;
        }
        if (got == 0) break;
        if (const void* nul = std::memchr(text.data() + used, '\0', std::size_t(got))) {
            input.nulByte = std::size_t(static_cast<const char*>(nul) - text.data());
            used += std::size_t(got);
            break;
        }
        used += std::size_t(got);
        if (used > limit) {
            input.problem = "is larger than " + limitText(limit);
            break;
        }
    }
    text.resize(used);
}

}  // namespace

TextInput readTextInput(const std::filesystem::path& path, const InputKind& kind, std::size_t padding) {
    TextInput input;
    const Limit limit = inputLimit();
    if (!limit.problem.empty()) {
        input.problem = limit.problem;
        return input;
    }
    const std::string name(kind.name);
    if (path == "-") {
        readAll(STDIN_FILENO, limit.bytes, 0, "cannot read standard input: ", input);
    } else {
        // stat before open: opening a device or FIFO can block or have effects.
        struct stat info{};
        if (::stat(path.c_str(), &info) != 0) {
            input.problem = errno == ENOENT || errno == ENOTDIR ? "no such " + name
                                                                : "cannot open " + name + ": " + std::strerror(errno);
            return input;
        }
        if (auto refused = refusedType(info, kind)) {
            input.problem = *refused;
            return input;
        }
        if (S_ISREG(info.st_mode) && std::uint64_t(info.st_size) > limit.bytes) {
            input.problem = "is " + std::to_string(info.st_size) + " bytes, larger than " + limitText(limit.bytes);
            return input;
        }
        const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
        if (fd < 0) {
            input.problem = "cannot open " + name + ": " + std::strerror(errno);
            return input;
        }
        const std::size_t hint = S_ISREG(info.st_mode) ? std::size_t(info.st_size) + padding + 1 : 0;
        readAll(fd, limit.bytes, hint, "cannot read " + name + ": ", input);
        ::close(fd);
    }
    input.text.reserve(input.text.size() + padding);
    return input;
}

}  // namespace rt
