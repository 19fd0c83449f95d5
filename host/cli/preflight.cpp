#include "preflight.h"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>

#include <sys/mman.h>
#include <sys/resource.h>

#include "error.h"

namespace rt {
namespace {

constexpr uint64_t kMiB = 1ull << 20;
// Float32 AOV channels the writer can add: depth Z, normal X Y Z, albedo R G B.
constexpr uint64_t kAovChannels = 7;

std::string gib(uint64_t bytes) {
    char text[32];
    std::snprintf(text, sizeof text, "%.2f GiB", double(bytes) / double(1ull << 30));
    return text;
}

std::optional<std::string> readFile(const char* path) {
    std::ifstream in(path);
    if (!in) return std::nullopt;
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

std::optional<uint64_t> parseUnsigned(std::string_view text) {
    uint64_t value = 0;
    auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (error != std::errc() || end == text.data()) return std::nullopt;
    return value;
}

// cgroup v2: memory.max ("max" or bytes) minus memory.current of this
// process's group; containers and CI runners limit memory this way.
std::optional<uint64_t> cgroupHeadroom() {
    auto self = readFile("/proc/self/cgroup");  // "0::/path" under cgroup v2
    if (!self || self->rfind("0::", 0) != 0) return std::nullopt;
    std::string group = self->substr(3, self->find('\n') - 3);
    std::string dir = "/sys/fs/cgroup" + (group == "/" ? std::string() : group);
    auto max = readFile((dir + "/memory.max").c_str());
    auto current = readFile((dir + "/memory.current").c_str());
    if (!max || !current) return std::nullopt;
    return cgroupHeadroomOf(*max, *current, readFile((dir + "/memory.stat").c_str()).value_or(""));
}

}  // namespace

std::optional<uint64_t> cgroupHeadroomOf(std::string_view max, std::string_view current, std::string_view stat) {
    auto limit = parseUnsigned(max), used = parseUnsigned(current);
    if (!limit || !used) return std::nullopt;  // "max": no limit
    uint64_t reclaimable = 0;
    constexpr std::string_view key = "inactive_file ";
    for (size_t at = 0; at < stat.size();) {
        const size_t end = std::min(stat.find('\n', at), stat.size());
        const std::string_view line = stat.substr(at, end - at);
        if (line.substr(0, key.size()) == key) reclaimable = parseUnsigned(line.substr(key.size())).value_or(0);
        at = end + 1;
    }
    const uint64_t held = *used > reclaimable ? *used - reclaimable : 0;
    return *limit > held ? *limit - held : 0;
}

MemoryEstimate estimateRenderMemory(const BufferPlan& plan, bool floatOutput, bool aovs) {
    MemoryEstimate e;
    e.width = plan.regionWidth;
    e.height = plan.regionHeight;
    const uint64_t pixels = uint64_t(plan.regionWidth) * plan.regionHeight;
    // Colour RGBA, plus the normal+depth and albedo RGBA images with AOVs.
    e.imageBytes = pixels * sizeof(float[4]) * (aovs ? 3 : 1);
    e.encodeBytes = pixels * (floatOutput ? sizeof(float[3]) : 3) + (aovs ? pixels * sizeof(float) * kAovChannels : 0);
    e.bufferBytes = plan.deviceBytes();
    return e;
}

std::optional<uint64_t> parseMemAvailable(std::string_view meminfo) {
    constexpr std::string_view key = "MemAvailable:";
    size_t at = meminfo.find(key);
    if (at == std::string_view::npos) return std::nullopt;
    std::string_view rest = meminfo.substr(at + key.size());
    rest.remove_prefix(std::min(rest.find_first_not_of(' '), rest.size()));
    auto kib = parseUnsigned(rest.substr(0, rest.find(' ')));
    if (!kib) return std::nullopt;
    return *kib * 1024;
}

std::optional<AvailableMemory> availableHostMemory() {
    std::optional<AvailableMemory> best;
    auto consider = [&](std::optional<uint64_t> bytes, const std::string& source) {
        if (bytes && (!best || *bytes < best->bytes)) best = AvailableMemory{*bytes, source};
    };
    if (auto meminfo = readFile("/proc/meminfo")) consider(parseMemAvailable(*meminfo), "MemAvailable in /proc/meminfo");
    consider(cgroupHeadroom(), "cgroup memory.max");
    if (const char* cap = std::getenv(kMemoryLimitVariable)) {
        const std::string_view text(cap);
        uint64_t mib = 0;
        const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), mib);
        if (text.empty() || error != std::errc() || end != text.data() + text.size() || mib == 0 ||
            mib > UINT64_MAX / kMiB)
            throw InputError(std::string("$") + kMemoryLimitVariable + " is \"" + std::string(text.substr(0, 40)) +
                             "\"; expected a positive whole number of MiB");
        consider(mib * kMiB, kMemoryLimitVariable);
    }
    return best;
}

bool addressSpaceCapped() {
    struct rlimit limit{};
    return ::getrlimit(RLIMIT_AS, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY;
}

uint64_t deviceCreationAddressSpace() {
    // lavapipe starts one rasterizer thread per CPU unless $LP_NUM_THREADS says otherwise.
    uint64_t threads = std::max(1u, std::thread::hardware_concurrency());
    if (const char* env = std::getenv("LP_NUM_THREADS")) {
        uint64_t value = 0;
        const std::string_view text(env);
        if (std::from_chars(text.data(), text.data() + text.size(), value).ec == std::errc()) threads = value;
    }
    return kDeviceAddressSpaceBase + threads * kDeviceAddressSpacePerThread;
}

void requireAddressSpace(uint64_t bytes, std::string_view forWhat) {
    if (!addressSpaceCapped()) return;
    // Reserving the room (no memory behind it) is the one exact test of what the cap leaves.
    void* room = ::mmap(nullptr, bytes, PROT_NONE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
    if (room != MAP_FAILED) {
        ::munmap(room, bytes);
        return;
    }
    struct rlimit limit{};
    ::getrlimit(RLIMIT_AS, &limit);
    throw FailureError("out of memory: the address-space limit (ulimit -v " + std::to_string(limit.rlim_cur / 1024) +
                       ") leaves less than the " + std::to_string(bytes / kMiB) + " MiB needed for " +
                       std::string(forWhat) + "; raise the limit");
}

void checkHostMemory(const MemoryEstimate& e, const std::optional<AvailableMemory>& available) {
    if (!available || e.hostBytes() <= available->bytes) return;
    throw InputError("image " + std::to_string(e.width) + "x" + std::to_string(e.height) + " needs about " +
                     gib(e.hostBytes()) + " of host memory (" + gib(e.imageBytes) + " image, " +
                     gib(e.encodeBytes) + " to encode, " + gib(e.bufferBytes) + " buffers) but " +
                     gib(available->bytes) + " is available (" + available->source + "); render a smaller image");
}

}  // namespace rt
