#include "kernel_cache.h"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "atomic_write.h"
#include "content_hash.h"
#include "error.h"
#include "fd_io.h"
#include "specialize_spirv.h"
#include "temp_files.h"

namespace rt::vk {
namespace {

constexpr uint32_t kMagic = 0x434B5452;  // "RTKC" as little-endian bytes
constexpr uint32_t kFormat = 1;
constexpr uint32_t kSpirvMagic = 0x07230203;
// A specialized kernel is smaller than the module it was made from; a file
// claiming more than this many words is not one of ours.
constexpr size_t kMaxWords = size_t(16) << 20;
constexpr auto kStaleTemporary = std::chrono::hours(1);

// What a file was made from, in the order its header holds it.
struct Identity {
    uint64_t module = 0;     // XXH64 of the module as built
    uint64_t optimizer = 0;  // XXH64 of the optimizer's version and passes
    Specialization values{};
};

Identity identityOf(std::span<const uint32_t> module, const Specialization& values) {
    const std::string_view optimizer = specializerIdentity();
    return {xxh64(std::as_bytes(module)), xxh64(std::as_bytes(std::span(optimizer.data(), optimizer.size()))), values};
}

constexpr size_t kHeaderBytes = 4 + 4 + 8 + 8 + 4 * RT_SPEC_COUNT + 8 + 8;

// The header: magic, format, module hash, optimizer hash, the values, the
// word count and the words' XXH64, each in the host's byte order (a cache of
// another byte order fails the magic and is a miss).
std::vector<uint8_t> headerOf(const Identity& id, std::span<const uint32_t> words) {
    std::vector<uint8_t> bytes(kHeaderBytes);
    size_t at = 0;
    auto put = [&bytes, &at](const auto& value) {
        std::memcpy(bytes.data() + at, &value, sizeof value);
        at += sizeof value;
    };
    put(kMagic);
    put(kFormat);
    put(id.module);
    put(id.optimizer);
    for (uint32_t v : id.values) put(v);
    put(uint64_t(words.size()));
    put(xxh64(std::as_bytes(words)));
    return bytes;
}

std::string hex16(uint64_t v) {
    char text[17];
    std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(v));
    return text;
}

// The file of a kernel: its name is a hash of its identity.
std::filesystem::path pathOf(const std::filesystem::path& dir, const Identity& id) {
    ContentHash key;
    key.addValue(id.module);
    key.addValue(id.optimizer);
    key.addValue(id.values);
    return dir / ("kernel-" + hex16(key.state) + ".spv");
}

bool isKernelFile(const std::string& name) {
    return name.size() == 7 + 16 + 4 && name.starts_with("kernel-") && name.ends_with(".spv");
}

// Removes the least recently used kernel files past the bound, and
// temporaries left by processes killed while writing one.
void evict(const std::filesystem::path& dir) {
    std::error_code ec;
    std::vector<std::pair<std::filesystem::file_time_type, std::filesystem::path>> kernels;
    const auto now = std::filesystem::file_time_type::clock::now();
    for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
        const std::string name = it->path().filename().string();
        std::error_code timeError;
        const auto written = std::filesystem::last_write_time(it->path(), timeError);
        if (timeError) continue;
        if (isKernelFile(name))
            kernels.emplace_back(written, it->path());
        else if (name.starts_with(".kernel-") && now - written > kStaleTemporary)
            std::filesystem::remove(it->path(), timeError);
    }
    if (kernels.size() <= kMaxCachedKernels) return;
    std::sort(kernels.begin(), kernels.end());
    for (size_t i = 0; i < kernels.size() - kMaxCachedKernels; ++i) std::filesystem::remove(kernels[i].second, ec);
}

}  // namespace

std::optional<std::filesystem::path> kernelCacheDirectory() {
    const char* disable = std::getenv("RAYTRACE_CACHE_DISABLE");
    if (disable != nullptr && std::string_view(disable) != "0") {
        if (std::string_view(disable) == "1") return std::nullopt;
        throw InputError("$RAYTRACE_CACHE_DISABLE is \"" + std::string(std::string_view(disable).substr(0, 40)) +
                         "\"; expected 0 or 1");
    }
    auto set = [](const char* name) -> const char* {
        const char* value = std::getenv(name);
        return value != nullptr && *value != '\0' ? value : nullptr;
    };
    if (const char* dir = set("RAYTRACE_CACHE_DIR")) return std::filesystem::path(dir);
    if (const char* dir = set("XDG_CACHE_HOME")) return std::filesystem::path(dir) / "raytrace";
    if (const char* dir = set("HOME")) return std::filesystem::path(dir) / ".cache" / "raytrace";
    return std::nullopt;
}

std::filesystem::path cachedKernelPath(const std::filesystem::path& dir, std::span<const uint32_t> module,
                                       const Specialization& values) {
    return pathOf(dir, identityOf(module, values));
}

std::optional<std::vector<uint32_t>> loadCachedKernel(const std::filesystem::path& dir, std::span<const uint32_t> module,
                                                      const Specialization& values) {
    const Identity id = identityOf(module, values);
    const int fd = ::open(pathOf(dir, id).c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
    if (fd < 0) return std::nullopt;
    std::optional<std::vector<uint32_t>> result;
    struct stat st {};
    if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && size_t(st.st_size) > kHeaderBytes &&
        (size_t(st.st_size) - kHeaderBytes) % 4 == 0 && (size_t(st.st_size) - kHeaderBytes) / 4 <= kMaxWords) {
        std::vector<uint8_t> header(kHeaderBytes);
        std::vector<uint32_t> words((size_t(st.st_size) - kHeaderBytes) / 4);
        uint8_t probe;
        if (readFully(fd, header.data(), header.size()) &&
            readFully(fd, words.data(), words.size() * 4) &&
            ::read(fd, &probe, 1) == 0 &&  // the file did not grow while read
            header == headerOf(id, words) && words[0] == kSpirvMagic) {
            result = std::move(words);
            ::futimens(fd, nullptr);  // just used; on a read-only cache it stays as it was
        }
    }
    ::close(fd);
    return result;
}

bool storeCachedKernel(const std::filesystem::path& dir, std::span<const uint32_t> module, const Specialization& values,
                       std::span<const uint32_t> specialized) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) return false;
    const Identity id = identityOf(module, values);
    const std::filesystem::path path = pathOf(dir, id);
    const std::filesystem::path temp = stagingPath(path, "tmp");
    const TempFileRegistration registered(temp.c_str());
    const std::vector<uint8_t> header = headerOf(id, specialized);
    ::unlink(temp.c_str());  // a stale temporary of a dead process with the same pid
    const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd < 0) return false;
    bool ok = writeFully(fd, header.data(), header.size()) == 0 &&
              writeFully(fd, specialized.data(), specialized.size_bytes()) == 0;
    ok = ::close(fd) == 0 && ok;
    ok = ok && ::rename(temp.c_str(), path.c_str()) == 0;
    if (!ok) {
        ::unlink(temp.c_str());
        return false;
    }
    evict(dir);
    return true;
}

}  // namespace rt::vk
