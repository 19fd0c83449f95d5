// The command line's table: the subcommands, each named once, and the render
// command's options, as CLI11 parses them. main runs what parseCommandLine
// returns.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace rt {

// The render command's options; an empty optional leaves the scene's value.
struct RenderArgs {
    std::string scene;
    std::string output;
    std::optional<int> width, height, maxDepth, samples;
    std::optional<float> aaThreshold;
    std::string device;
    std::optional<std::string> triangle, sphere, cylinder, offset, precision;
    std::optional<float> epsilon;
    int quality;              // JPEG quality; defaults to WriteOptions' (image.h)
    uint32_t tilePixels = 0;  // 0 = the renderer's default
    std::optional<unsigned> threads;  // a CPU device's threads; none = every core
    bool exrHalf = false;
    bool quiet = false;
    bool stats = false;
    std::string statsJson;
    std::string accel = "auto";
    bool noSpecialize = false;
    std::vector<std::string> aovs;
    std::string region, tile;
    bool continueRender = false;  // --continue: render only what an interrupted run did not keep
};

// The stitch command's: bands of one render in, the whole image out.
struct StitchArgs {
    std::vector<std::string> bands;
    std::string output;
    int quality;  // as RenderArgs'
    bool exrHalf = false;
    bool quiet = false;
};

enum class Command { Render, Stitch, Validate, Info, Devices };

struct CommandLine {
    Command command = Command::Devices;
    RenderArgs render;      // Command::Render
    StitchArgs stitch;      // Command::Stitch
    std::string sceneFile;  // Command::Validate and Command::Info
    std::vector<std::filesystem::path> allowRead;  // --allow-read, for every command that reads a scene
    // --help or --version: the text is printed, exit with this code.
    std::optional<int> printedExitCode;
};

// Throws InputError "<what is wrong> (see raytrace --help)" for a usage error.
CommandLine parseCommandLine(int argc, char** argv);

}  // namespace rt
