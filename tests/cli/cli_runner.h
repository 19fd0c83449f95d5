// Runs the real raytrace binary (the one the build produced) the way a user's
// shell would, and captures exit code, stdout and stderr; plus temporary
// directories and OpenImageIO read-back for the CLI tests.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace rt::test {

struct CliResult {
    int exitCode = -1;
    std::string out, err;
};

// Single-quotes `arg` for /bin/sh.
std::string shellQuote(const std::string& arg);
// Each word quoted, joined by spaces.
std::string shellWords(const std::vector<std::string>& words);

// Runs `command` (a /bin/sh line) in `dir`, capturing its output.
CliResult runShell(const std::string& command, const std::filesystem::path& dir);

// Runs the raytrace binary with `args`; `prefix` goes before it on the shell
// line (environment assignments), `stdinFile` feeds standard input.
CliResult runRaytrace(const std::vector<std::string>& args, const std::filesystem::path& dir,
                      const std::string& prefix = "", const std::filesystem::path& stdinFile = {});

// The device `raytrace render` picks on this machine: the one `raytrace
// devices` marks "(default)", so tests need not assume lavapipe.
struct ListedDevice {
    std::string index, name, type;  // as listed: "0", "llvmpipe (LLVM 15.0.6, 256 bits)", "CPU"
};
const ListedDevice& defaultDevice();

std::filesystem::path raytraceBinary();
std::filesystem::path scenesDir();

// A fresh, empty directory under the system temp dir, removed on destruction.
struct TempDir {
    std::filesystem::path path;
    TempDir();
    ~TempDir();
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
};

void writeText(const std::filesystem::path& path, const std::string& text);

// An image read back through OpenImageIO as float, with its channel names and formats.
struct ReadImage {
    int width = 0, height = 0;
    std::vector<std::string> channels;
    std::vector<std::string> formats;  // per channel: "uint8", "half", "float"
    std::vector<float> values;         // interleaved
    std::string software, description;

    int channel(const std::string& name) const;  // index, or -1
    float at(int x, int y, const std::string& name) const;
};
ReadImage readImage(const std::filesystem::path& path);

}  // namespace rt::test
