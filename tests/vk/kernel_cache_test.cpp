// The cache of specialized kernels (kernel_cache.h): what it gives back is
// exactly what was stored for the same module and values, any damage to a
// file is a miss, a write that fails part way leaves nothing, and the cache
// stays within its bound.
#include "kernel_cache.h"

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <numeric>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "error.h"

namespace fs = std::filesystem;
using rt::Specialization;

namespace {

struct TempDir {
    fs::path path;
    TempDir() {
        std::string pattern = (fs::temp_directory_path() / "rt-kernel-cache-XXXXXX").string();
        path = ::mkdtemp(pattern.data());
    }
    ~TempDir() {
        std::error_code ec;
        fs::remove_all(path, ec);
    }
};

// A stand-in for the module as built, and one for its specialized kernel
// (both start with SPIR-V's magic word; the cache does not parse further).
std::vector<uint32_t> words(size_t count, uint32_t seed) {
    std::vector<uint32_t> w(count);
    std::iota(w.begin(), w.end(), seed);
    w[0] = 0x07230203;
    return w;
}

Specialization valuesWith(uint32_t first) {
    Specialization v{};
    std::iota(v.begin(), v.end(), first);
    return v;
}

std::vector<char> bytesOf(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return std::vector<char>(std::istreambuf_iterator<char>(in), {});
}

void writeBytes(const fs::path& path, const std::vector<char>& bytes) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), std::streamsize(bytes.size()));
}

std::vector<std::string> listing(const fs::path& dir) {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

// Sets (or with nullptr unsets) an environment variable for one test.
class ScopedEnv {
public:
    ScopedEnv(const char* name, const char* value) : name_(name) {
        if (const char* old = std::getenv(name)) old_ = old;
        if (value) ::setenv(name, value, 1);
        else ::unsetenv(name);
    }
    ~ScopedEnv() {
        if (old_) ::setenv(name_, old_->c_str(), 1);
        else ::unsetenv(name_);
    }

private:
    const char* name_;
    std::optional<std::string> old_;
};

}  // namespace

TEST(KernelCache, GivesBackWhatWasStoredForTheSameModuleAndValues) {
    TempDir dir;
    const auto module = words(500, 1), kernel = words(200, 9);
    const Specialization values = valuesWith(3);
    EXPECT_FALSE(rt::vk::loadCachedKernel(dir.path, module, values));
    ASSERT_TRUE(rt::vk::storeCachedKernel(dir.path, module, values, kernel));
    EXPECT_EQ(rt::vk::loadCachedKernel(dir.path, module, values), kernel);
    EXPECT_EQ(listing(dir.path), std::vector<std::string>{rt::vk::cachedKernelPath(dir.path, module, values).filename()});
}

TEST(KernelCache, AnotherModuleOrAnotherValueIsAMiss) {
    TempDir dir;
    const auto module = words(500, 1), kernel = words(200, 9);
    const Specialization values = valuesWith(3);
    ASSERT_TRUE(rt::vk::storeCachedKernel(dir.path, module, values, kernel));
    auto otherModule = module;
    otherModule[250] ^= 1u;
    EXPECT_FALSE(rt::vk::loadCachedKernel(dir.path, otherModule, values));
    for (size_t i = 0; i < values.size(); ++i) {
        Specialization other = values;
        other[i] += 1;
        EXPECT_FALSE(rt::vk::loadCachedKernel(dir.path, module, other)) << "value " << i;
    }
}

// The file of one pair, damaged in every way a byte can be: cut at each
// length, grown by one byte, each byte's lowest bit flipped. Each is a miss,
// and the damaged file is then made again by a store.
TEST(KernelCache, AFileCutShortGrownOrWithAnyByteChangedIsAMiss) {
    TempDir dir;
    const auto module = words(100, 1), kernel = words(40, 9);
    const Specialization values = valuesWith(3);
    ASSERT_TRUE(rt::vk::storeCachedKernel(dir.path, module, values, kernel));
    const fs::path file = rt::vk::cachedKernelPath(dir.path, module, values);
    const std::vector<char> whole = bytesOf(file);
    ASSERT_GT(whole.size(), kernel.size() * 4);
    for (size_t length = 0; length < whole.size(); ++length) {
        writeBytes(file, std::vector<char>(whole.begin(), whole.begin() + std::ptrdiff_t(length)));
        EXPECT_FALSE(rt::vk::loadCachedKernel(dir.path, module, values)) << "cut to " << length << " bytes";
    }
    std::vector<char> grown = whole;
    grown.push_back(0);
    writeBytes(file, grown);
    EXPECT_FALSE(rt::vk::loadCachedKernel(dir.path, module, values));
    for (size_t i = 0; i < whole.size(); ++i) {
        std::vector<char> flipped = whole;
        flipped[i] = char(flipped[i] ^ 1);
        writeBytes(file, flipped);
        EXPECT_FALSE(rt::vk::loadCachedKernel(dir.path, module, values)) << "byte " << i << " changed";
    }
    ASSERT_TRUE(rt::vk::storeCachedKernel(dir.path, module, values, kernel));
    EXPECT_EQ(rt::vk::loadCachedKernel(dir.path, module, values), kernel);
}

TEST(KernelCache, WordsThatAreNotSpirvAreAMiss) {
    TempDir dir;
    const auto module = words(100, 1);
    auto notSpirv = words(40, 9);
    notSpirv[0] = 0x12345678;
    ASSERT_TRUE(rt::vk::storeCachedKernel(dir.path, module, valuesWith(0), notSpirv));
    EXPECT_FALSE(rt::vk::loadCachedKernel(dir.path, module, valuesWith(0)));
}

TEST(KernelCache, ADirectoryThatCannotBeMadeStoresNothing) {
    TempDir dir;
    writeBytes(dir.path / "file", {'x'});
    EXPECT_FALSE(rt::vk::storeCachedKernel(dir.path / "file" / "cache", words(10, 1), valuesWith(0), words(5, 2)));
    EXPECT_FALSE(rt::vk::loadCachedKernel(dir.path / "file" / "cache", words(10, 1), valuesWith(0)));
    EXPECT_EQ(listing(dir.path), std::vector<std::string>{"file"});
}

// A write that fails part way (EFBIG under RLIMIT_FSIZE, in a child process,
// SIGXFSZ ignored): the store says so and leaves neither the file nor its
// temporary.
TEST(KernelCache, AWriteThatFailsPartWayLeavesNothing) {
    TempDir dir;
    const auto module = words(100, 1), kernel = words(4000, 9);  // 16 KB, past the 1 KB limit
    pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
        std::signal(SIGXFSZ, SIG_IGN);
        rlimit limit{1024, 1024};
        ::setrlimit(RLIMIT_FSIZE, &limit);
        const bool stored = rt::vk::storeCachedKernel(dir.path, module, valuesWith(0), kernel);
        ::_exit(stored ? 1 : 0);
    }
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 0) << "the store reported success";
    EXPECT_EQ(listing(dir.path), std::vector<std::string>{});
    EXPECT_FALSE(rt::vk::loadCachedKernel(dir.path, module, valuesWith(0)));
}

// Past the bound the least recently used go: each file's time is set apart by
// a minute, the oldest is then read (which makes it the most recent), and one
// more store removes the next oldest instead.
TEST(KernelCache, KeepsTheMostRecentlyUsedWithinTheBound) {
    TempDir dir;
    const auto module = words(50, 1), kernel = words(20, 9);
    const size_t bound = rt::vk::kMaxCachedKernels;
    const auto start = fs::file_time_type::clock::now() - std::chrono::hours(2);
    for (uint32_t i = 0; i < bound; ++i) {
        ASSERT_TRUE(rt::vk::storeCachedKernel(dir.path, module, valuesWith(i), kernel));
        fs::last_write_time(rt::vk::cachedKernelPath(dir.path, module, valuesWith(i)), start + std::chrono::minutes(i));
    }
    EXPECT_EQ(listing(dir.path).size(), bound);
    EXPECT_TRUE(rt::vk::loadCachedKernel(dir.path, module, valuesWith(0)));  // now the most recent
    ASSERT_TRUE(rt::vk::storeCachedKernel(dir.path, module, valuesWith(1000), kernel));
    EXPECT_EQ(listing(dir.path).size(), bound);
    EXPECT_TRUE(rt::vk::loadCachedKernel(dir.path, module, valuesWith(0)));
    EXPECT_FALSE(rt::vk::loadCachedKernel(dir.path, module, valuesWith(1)));  // the least recent, removed
    EXPECT_TRUE(rt::vk::loadCachedKernel(dir.path, module, valuesWith(2)));
    EXPECT_TRUE(rt::vk::loadCachedKernel(dir.path, module, valuesWith(1000)));
}

TEST(KernelCache, TemporariesAnHourOldAreRemovedAndNewerOnesKept) {
    TempDir dir;
    writeBytes(dir.path / ".kernel-0123456789abcdef.tmp99.spv", {'x'});
    writeBytes(dir.path / ".kernel-fedcba9876543210.tmp98.spv", {'y'});
    fs::last_write_time(dir.path / ".kernel-0123456789abcdef.tmp99.spv",
                        fs::file_time_type::clock::now() - std::chrono::minutes(61));
    writeBytes(dir.path / "notes.txt", {'z'});  // not the cache's: left alone
    ASSERT_TRUE(rt::vk::storeCachedKernel(dir.path, words(10, 1), valuesWith(0), words(5, 2)));
    EXPECT_EQ(listing(dir.path),
              (std::vector<std::string>{".kernel-fedcba9876543210.tmp98.spv",
                                        rt::vk::cachedKernelPath(dir.path, words(10, 1), valuesWith(0)).filename(),
                                        "notes.txt"}));
}

TEST(KernelCacheDirectory, FromTheFirstVariableSetAndNotEmpty) {
    ScopedEnv disable("RAYTRACE_CACHE_DISABLE", nullptr), dir("RAYTRACE_CACHE_DIR", "/c/own"),
        xdg("XDG_CACHE_HOME", "/c/xdg"), home("HOME", "/c/home");
    EXPECT_EQ(rt::vk::kernelCacheDirectory(), fs::path("/c/own"));
    ::setenv("RAYTRACE_CACHE_DIR", "", 1);
    EXPECT_EQ(rt::vk::kernelCacheDirectory(), fs::path("/c/xdg/raytrace"));
    ::setenv("XDG_CACHE_HOME", "", 1);
    EXPECT_EQ(rt::vk::kernelCacheDirectory(), fs::path("/c/home/.cache/raytrace"));
    ::unsetenv("HOME");
    EXPECT_EQ(rt::vk::kernelCacheDirectory(), std::nullopt);
}

TEST(KernelCacheDirectory, DisabledByOneAndRefusedForAnythingButZeroOrOne) {
    ScopedEnv disable("RAYTRACE_CACHE_DISABLE", "1"), dir("RAYTRACE_CACHE_DIR", "/c/own");
    EXPECT_EQ(rt::vk::kernelCacheDirectory(), std::nullopt);
    ::setenv("RAYTRACE_CACHE_DISABLE", "0", 1);
    EXPECT_EQ(rt::vk::kernelCacheDirectory(), fs::path("/c/own"));
    for (const char* bad : {"", "yes", "2", "1 "}) {
        ::setenv("RAYTRACE_CACHE_DISABLE", bad, 1);
        try {
            rt::vk::kernelCacheDirectory();
            ADD_FAILURE() << "accepted \"" << bad << "\"";
        } catch (const rt::InputError& e) {
            EXPECT_EQ(std::string(e.what()), std::string("$RAYTRACE_CACHE_DISABLE is \"") + bad + "\"; expected 0 or 1");
        }
    }
}
