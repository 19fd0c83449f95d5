#include "input_file.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdlib>
#include <cstring>
#include <string>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "scene_loader.h"

namespace rt {

namespace {

constexpr std::size_t kChunkBytes = std::size_t(4) << 20;

// A refused input: "<shownAs>: <reason>".
[[noreturn]] void refuse(const std::string& shownAs, const std::string& reason) {
    throw SceneError(shownAs + ": " + reason);
}

std::uint64_t inputLimit(const std::string& shownAs) {
    const char* value = std::getenv(kMaxInputBytesVariable);
    if (value == nullptr) return kDefaultMaxInputBytes;
    const std::string_view text(value);
    std::uint64_t bytes = 0;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), bytes);
    if (text.empty() || error != std::errc() || end != text.data() + text.size() || bytes == 0) {
        refuse(shownAs, std::string("$") + kMaxInputBytesVariable + " is \"" + std::string(text) +
                            "\"; expected a positive whole number of bytes");
    }
    return bytes;
}

std::string limitText(std::uint64_t bytes) {
    return "the input limit of " + std::to_string(bytes) + " bytes (set $" + kMaxInputBytesVariable +
           " to change it)";
}

// Refuses what can never be a finite text file.
void refuseNonText(const struct stat& info, const InputKind& kind, const std::string& shownAs) {
    const std::string expected = "; expected " + std::string(kind.expected);
    if (S_ISDIR(info.st_mode)) refuse(shownAs, "is a directory" + expected);
    if (S_ISCHR(info.st_mode)) refuse(shownAs, "is a character device" + expected);
    if (S_ISBLK(info.st_mode)) refuse(shownAs, "is a block device" + expected);
    if (S_ISSOCK(info.st_mode)) refuse(shownAs, "is a socket" + expected);
}

// Closes the descriptor on every way out, a refusal included.
struct OpenFile {
    int fd = -1;
    ~OpenFile() {
        if (fd >= 0) ::close(fd);
    }
};

// Reads fd to its end into input.text, chunk by chunk, stopping at the first
// chunk with a NUL byte when `stopAtNul` (text); refuses an input past the
// limit or a failed read.
void readAll(int fd, std::uint64_t limit, std::size_t sizeHint, const std::string& readFailure,
             const std::string& shownAs, bool stopAtNul, TextInput& input) {
    std::string& text = input.text;
    text.reserve(sizeHint);
    std::size_t used = 0;
    for (;;) {
        // Grows only when full, so a regular file is read into the one buffer sized for it.
        if (used == text.size()) text.resize(std::max(text.capacity(), used + kChunkBytes));
        const ssize_t got = ::read(fd, text.data() + used, text.size() - used);
        if (got < 0) {
            if (errno == EINTR) continue;
            refuse(shownAs, readFailure + std::strerror(errno));
        }
        if (got == 0) break;
        const void* nul = stopAtNul ? std::memchr(text.data() + used, '\0', std::size_t(got)) : nullptr;
        if (nul) {
            input.nulByte = std::size_t(static_cast<const char*>(nul) - text.data());
            used += std::size_t(got);
            break;
        }
        used += std::size_t(got);
        if (used > limit) refuse(shownAs, "is larger than " + limitText(limit));
    }
    text.resize(used);
}

TextInput readInput(const std::filesystem::path& path, const InputKind& kind, const std::string& shownAs,
                    std::size_t padding, bool stopAtNul) {
    TextInput input;
    const std::uint64_t limit = inputLimit(shownAs);
    const std::string name(kind.name);
    if (path == "-") {
        readAll(STDIN_FILENO, limit, 0, "cannot read standard input: ", shownAs, stopAtNul, input);
    } else {
        // stat before open: opening a device or FIFO can block or have effects.
        struct stat info{};
        if (::stat(path.c_str(), &info) != 0)
            refuse(shownAs, errno == ENOENT || errno == ENOTDIR ? "no such " + name
                                                                : "cannot open " + name + ": " + std::strerror(errno));
        refuseNonText(info, kind, shownAs);
        if (S_ISREG(info.st_mode) && std::uint64_t(info.st_size) > limit)
            refuse(shownAs, "is " + std::to_string(info.st_size) + " bytes, larger than " + limitText(limit));
        const OpenFile file{::open(path.c_str(), O_RDONLY | O_CLOEXEC)};
        if (file.fd < 0) refuse(shownAs, "cannot open " + name + ": " + std::strerror(errno));
        const std::size_t hint = S_ISREG(info.st_mode) ? std::size_t(info.st_size) + padding + 1 : 0;
        readAll(file.fd, limit, hint, "cannot read " + name + ": ", shownAs, stopAtNul, input);
    }
    input.text.reserve(input.text.size() + padding);
    return input;
}

}  // namespace

TextInput readTextInput(const std::filesystem::path& path, const InputKind& kind, const std::string& shownAs,
                        std::size_t padding) {
    return readInput(path, kind, shownAs, padding, true);
}

std::string readBinaryInput(const std::filesystem::path& path, const InputKind& kind, const std::string& shownAs) {
    return std::move(readInput(path, kind, shownAs, 0, false).text);
}

}  // namespace rt
