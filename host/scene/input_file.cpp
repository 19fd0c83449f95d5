#include "input_file.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <vector>
#include <string>
#include <system_error>
#include <utility>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "error.h"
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
// limit or a failed read. A regular file's buffer is reserved whole only once its first chunk
// held no NUL, and filled (and so touched) one chunk at a time: a sparse file of gigabytes of
// zeros costs one chunk, and reserves nothing an address-space cap (or ASan's shadow) would pay for.
void readAll(int fd, std::uint64_t limit, std::size_t sizeHint, const std::string& readFailure,
             const std::string& shownAs, bool stopAtNul, TextInput& input) {
    std::string& text = input.text;
    std::size_t used = 0;
    for (;;) {
        // A chunk, but never past the size hint while under it: a file of its
        // fstat size then never makes the string double (and copy itself) for
        // its last chunk, which cost a million-sphere scene a tenth of its load.
        if (used == text.size()) {
            const std::size_t next = used + kChunkBytes;
            text.resize(sizeHint > used && sizeHint < next ? sizeHint : next);
        }
        const ssize_t got = ::read(fd, text.data() + used, std::min(text.size() - used, kChunkBytes));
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
        if (text.capacity() < sizeHint) text.reserve(sizeHint);
    }
    text.resize(used);
}

// Folders allowed for every scene, resolved: set once by allowReadsUnder.
std::vector<std::filesystem::path>& widenedFolders() {
    static std::vector<std::filesystem::path> folders;
    return folders;
}

// The folders the scene being loaded on this thread may read under.
thread_local std::vector<std::filesystem::path> tAllowedFolders;
thread_local std::vector<OpenedInput> tOpenedInputs;

// `folder` resolved (symlinks, "..", "."), or nullopt if it is not an existing directory.
std::optional<std::filesystem::path> resolvedFolder(const std::filesystem::path& folder) {
    std::error_code error;
    std::filesystem::path resolved = std::filesystem::canonical(folder.empty() ? "." : folder, error);
    if (error || !std::filesystem::is_directory(resolved, error)) return std::nullopt;
    return resolved;
}

bool isUnder(const std::filesystem::path& path, const std::filesystem::path& folder) {
    return std::mismatch(folder.begin(), folder.end(), path.begin(), path.end()).first == folder.end();
}

void widen(const std::filesystem::path& folder, const std::string& namedAs) {
    const auto resolved = resolvedFolder(folder);
    if (!resolved) throw InputError(namedAs + ": " + folder.string() + " is not a directory");
    widenedFolders().push_back(*resolved);
}

// The path a scene refers to, resolved, if the scene may read it.
std::filesystem::path checkAllowed(const std::filesystem::path& path,
                                   const std::string& shownAs) {
    std::error_code error;
    const std::filesystem::path resolved = std::filesystem::weakly_canonical(path, error);
    if (!error) {
        for (const std::filesystem::path& folder : tAllowedFolders)
            if (isUnder(resolved, folder)) return resolved;
    }
    std::string folders = tAllowedFolders.empty() ? std::string("none") : tAllowedFolders.front().string();
    if (tAllowedFolders.size() > 1) folders += " and " + std::to_string(tAllowedFolders.size() - 1) + " more";
    refuse(shownAs, (error || resolved == path ? std::string("is") : "resolves to " + resolved.string() + ",") +
                        " outside the folders this scene may read (" + folders + "); allow its folder with " +
                        "--allow-read DIR or $" + kAllowReadVariable);
}

}  // namespace

void allowReadsUnder(const std::vector<std::filesystem::path>& folders) {
    widenedFolders().clear();
    for (const std::filesystem::path& folder : folders) widen(folder, "--allow-read " + folder.string());
    const char* list = std::getenv(kAllowReadVariable);
    if (list == nullptr) return;
    std::string_view rest(list);
    for (;;) {
        const std::size_t colon = rest.find(':');
        const std::string_view entry = rest.substr(0, colon);
        if (entry.empty()) {
            throw InputError(std::string("$") + kAllowReadVariable + " has an empty entry; expected folders separated by ':'");
        }
        widen(std::string(entry), std::string("$") + kAllowReadVariable);
        if (colon == std::string_view::npos) break;
        rest.remove_prefix(colon + 1);
    }
}

SceneReadScope::SceneReadScope(const std::filesystem::path& sceneFolder) : previous_(std::move(tAllowedFolders)) {
    tAllowedFolders.clear();
    if (auto own = resolvedFolder(sceneFolder)) tAllowedFolders.push_back(*own);
    tAllowedFolders.insert(tAllowedFolders.end(), widenedFolders().begin(), widenedFolders().end());
}

SceneReadScope::~SceneReadScope() { tAllowedFolders = std::move(previous_); }

int openSceneInput(const std::filesystem::path& requested, const InputKind& kind, const std::string& shownAs) {
    const std::filesystem::path path = kind.referencedByScene ? checkAllowed(requested, shownAs) : requested;
    const std::string name(kind.name);
    // stat before open: opening a device or FIFO can block or have effects.
    struct stat info{};
    if (::stat(path.c_str(), &info) != 0)
        refuse(shownAs, errno == ENOENT || errno == ENOTDIR ? "no such " + name
                                                            : "cannot open " + name + ": " + std::strerror(errno));
    refuseNonText(info, kind, shownAs);
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) refuse(shownAs, "cannot open " + name + ": " + std::strerror(errno));
    if (S_ISREG(info.st_mode)) tOpenedInputs.push_back({info.st_dev, info.st_ino, name + " " + shownAs});
    return fd;
}

std::vector<OpenedInput> takeOpenedInputs() { return std::exchange(tOpenedInputs, {}); }

std::size_t openedInputCount() { return tOpenedInputs.size(); }

void forgetOpenedInputsAfter(std::size_t count) {
    if (count < tOpenedInputs.size()) tOpenedInputs.resize(count);
}

namespace {

TextInput readInput(const std::filesystem::path& path, const InputKind& kind, const std::string& shownAs,
                    std::size_t padding, bool stopAtNul) {
    TextInput input;
    const std::uint64_t limit = inputLimit(shownAs);
    const std::string name(kind.name);
    if (path == "-") {
        readAll(STDIN_FILENO, limit, 0, "cannot read standard input: ", shownAs, stopAtNul, input);
    } else {
        const OpenFile file{openSceneInput(path, kind, shownAs)};
        struct stat info{};
        if (::fstat(file.fd, &info) != 0) refuse(shownAs, "cannot read " + name + ": " + std::strerror(errno));
        if (S_ISREG(info.st_mode) && std::uint64_t(info.st_size) > limit)
            refuse(shownAs, "is " + std::to_string(info.st_size) + " bytes, larger than " + limitText(limit));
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
