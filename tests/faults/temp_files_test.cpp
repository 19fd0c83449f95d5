// The table a second Ctrl-C unlinks from: registered files go, unregistered
// ones stay, and a full table or an overlong path is reported, not truncated.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

#include <gtest/gtest.h>

#include "temp_files.h"

namespace rt {
namespace {

namespace fs = std::filesystem;

fs::path touch(const std::string& name) {
    fs::path path = fs::temp_directory_path() / (name + std::to_string(::getpid()));
    std::ofstream(path) << "partial image";
    return path;
}

TEST(TempFiles, UnlinksRegisteredFilesOnly) {
    fs::path registered = touch("rt-temp-registered"), released = touch("rt-temp-released");
    {
        TempFileRegistration keep(registered.c_str());
        { TempFileRegistration gone(released.c_str()); }  // renamed into place, say
        unlinkTempFiles();
        EXPECT_FALSE(fs::exists(registered));
        EXPECT_TRUE(fs::exists(released));
    }
    fs::remove(released);
}

TEST(TempFiles, UnregisterByPath) {
    fs::path path = touch("rt-temp-unregistered");
    ASSERT_TRUE(registerTempFile(path.c_str()));
    unregisterTempFile(path.c_str());
    unlinkTempFiles();
    EXPECT_TRUE(fs::exists(path));
    fs::remove(path);
}

TEST(TempFiles, AFullTableOrAnOverlongPathIsRefused) {
    EXPECT_FALSE(registerTempFile(std::string(kMaxTempPathBytes, 'x').c_str()));
    std::vector<TempFileRegistration> all;
    for (size_t i = 0; i < kMaxTempFiles; ++i) all.emplace_back(("/nonexistent/rt-temp-" + std::to_string(i)).c_str());
    EXPECT_FALSE(registerTempFile("/nonexistent/one-too-many"));
    all.pop_back();
    ASSERT_TRUE(registerTempFile("/nonexistent/fits-again"));
    unregisterTempFile("/nonexistent/fits-again");
}

}  // namespace
}  // namespace rt
