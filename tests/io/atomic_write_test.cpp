// The all-or-none writer on its own (no image encoding, no device): replacing,
// a write that fails part way (EFBIG under RLIMIT_FSIZE in a child process),
// and a rename that fails after earlier files were already moved into place.
#include <gtest/gtest.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "atomic_write.h"

namespace fs = std::filesystem;

namespace {

struct TempDir {
    fs::path path;
    TempDir() {
        std::string pattern = (fs::temp_directory_path() / "rt_atomic_XXXXXX").string();
        path = ::mkdtemp(pattern.data());
    }
    ~TempDir() { fs::remove_all(path); }
};

std::vector<uint8_t> bytesOf(const std::string& text) { return {text.begin(), text.end()}; }

std::string readFile(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void plant(const fs::path& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

std::vector<std::string> listing(const fs::path& dir) {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

}  // namespace

TEST(AtomicWrite, CreatesAndReplacesLeavingNoTemporary) {
    TempDir dir;
    fs::path a = dir.path / "a.png", b = dir.path / "b.depth.exr";
    plant(a, "old a");
    rt::writeFilesAtomically({{a, bytesOf("new a")}, {b, bytesOf("new b")}});
    EXPECT_EQ(readFile(a), "new a");
    EXPECT_EQ(readFile(b), "new b");
    EXPECT_EQ(listing(dir.path), (std::vector<std::string>{"a.png", "b.depth.exr"}));
}

TEST(AtomicWrite, StagingPathIsAHiddenSiblingWithTheExtension) {
    fs::path staged = rt::stagingPath("out/y.PNG", "tmp");
    EXPECT_EQ(staged.parent_path(), fs::path("out"));
    EXPECT_EQ(staged.filename().string(), ".y.tmp" + std::to_string(::getpid()) + ".png");
    EXPECT_EQ(rt::stagingPath("y.png", "old").parent_path(), fs::path("."));
}

// In a child: RLIMIT_FSIZE of 100 bytes with SIGXFSZ ignored, so write() past
// it fails with EFBIG. The child sends the error text back through a pipe.
TEST(AtomicWrite, FileTooLargeKeepsTheOldFileAndNamesThePath) {
    TempDir dir;
    fs::path target = dir.path / "y.png";
    plant(target, "old image");
    int pipeFds[2];
    ASSERT_EQ(::pipe(pipeFds), 0);
    pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
        ::close(pipeFds[0]);
        std::signal(SIGXFSZ, SIG_IGN);
        rlimit limit{100, 100};
        ::setrlimit(RLIMIT_FSIZE, &limit);
        std::string message = "no error";
        try {
            rt::writeFilesAtomically({{target, std::vector<uint8_t>(4096, 7)}});
        } catch (const rt::FileError& e) {
            message = e.what();
        }
        ssize_t written = ::write(pipeFds[1], message.data(), message.size());
        ::_exit(written == ssize_t(message.size()) ? 0 : 3);
    }
    ::close(pipeFds[1]);
    std::string message;
    char buf[256];
    for (ssize_t n; (n = ::read(pipeFds[0], buf, sizeof buf)) > 0;) message.append(buf, size_t(n));
    ::close(pipeFds[0]);
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    EXPECT_EQ(message, target.string() + ": File too large");
    EXPECT_EQ(readFile(target), "old image");
    EXPECT_EQ(listing(dir.path), std::vector<std::string>{"y.png"});
}

// The second rename fails (its target became a directory after the checks):
// the first target, already replaced, gets its old contents back, and a
// target that did not exist before is removed again.
TEST(AtomicWrite, FailedLaterRenameRestoresEarlierFiles) {
    TempDir dir;
    fs::path existing = dir.path / "y.png", fresh = dir.path / "y.normal.exr", blocked = dir.path / "y.depth.exr";
    plant(existing, "old colour");
    fs::create_directory(blocked);
    plant(blocked / "inside", "keeps the directory non-empty");
    try {
        rt::writeFilesAtomically({{existing, bytesOf("new colour")}, {fresh, bytesOf("new normal")},
                                  {blocked, bytesOf("new depth")}});
        FAIL() << "the rename over a directory succeeded";
    } catch (const rt::FileError& e) {
        EXPECT_EQ(std::string(e.what()), blocked.string() + ": Is a directory");
    }
    EXPECT_EQ(readFile(existing), "old colour");
    EXPECT_FALSE(fs::exists(fresh));
    EXPECT_EQ(listing(dir.path), (std::vector<std::string>{"y.depth.exr", "y.png"}));
}
