// The table a second Ctrl-C unlinks from: registered files go, released ones
// stay, and a full table or an overlong path registers nothing (never a
// truncated path).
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

TEST(TempFiles, AnOverlongPathTakesNoSlot) {
    TempFileRegistration overlong(std::string(kMaxTempPathBytes, 'x').c_str());
    std::vector<TempFileRegistration> all;
    for (size_t i = 0; i + 1 < kMaxTempFiles; ++i)
        all.emplace_back(("/nonexistent/rt-temp-" + std::to_string(i)).c_str());
    fs::path last = touch("rt-temp-last-slot");
    {
        TempFileRegistration lastSlot(last.c_str());
        unlinkTempFiles();
    }
    EXPECT_FALSE(fs::exists(last)) << "the overlong path took a slot";
    fs::remove(last);
}

TEST(TempFiles, AFullTableRegistersNoMore) {
    std::vector<TempFileRegistration> all;
    for (size_t i = 0; i < kMaxTempFiles; ++i) all.emplace_back(("/nonexistent/rt-temp-" + std::to_string(i)).c_str());
    fs::path extra = touch("rt-temp-one-too-many");
    {
        TempFileRegistration tooMany(extra.c_str());
        unlinkTempFiles();
        EXPECT_TRUE(fs::exists(extra)) << "a full table registered one more";
    }
    all.pop_back();
    {
        TempFileRegistration fits(extra.c_str());
        unlinkTempFiles();
        EXPECT_FALSE(fs::exists(extra)) << "a freed slot must take the next file";
    }
    fs::remove(extra);
}

}  // namespace
}  // namespace rt
