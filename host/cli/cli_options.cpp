#include "cli_options.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <string_view>

#include <CLI/CLI.hpp>

#include "aov_files.h"
#include "buffer_plan.h"
#include "cpu_threads.h"
#include "error.h"
#include "gpu_scene.h"
#include "image.h"
#include "methods.h"
#include "scene.h"
#include "version.h"

namespace rt {
namespace {

struct Subcommand {
    Command command;
    const char* name;
    const char* description;
};

// Every subcommand, in the order help lists them.
constexpr Subcommand kSubcommands[] = {
    {Command::Render, "render", "Render a scene file to an image"},
    {Command::Stitch, "stitch", "Assemble the .exr bands of --tile or --region renders into the whole image"},
    {Command::Validate, "validate", "Check a scene file without rendering (exit 0 and \"ok\", or 2)"},
    {Command::Info, "info", "Print a scene's primitive, light and material counts and bounds"},
    {Command::Devices, "devices", "List Vulkan devices and whether the renderer can use them"},
};

// "render, validate, info or devices".
std::string subcommandList() {
    std::string list;
    for (size_t i = 0; i < std::size(kSubcommands); ++i) {
        if (i > 0) list += i + 1 == std::size(kSubcommands) ? " or " : ", ";
        list += kSubcommands[i].name;
    }
    return list;
}

bool isSubcommand(const std::string& word) {
    return std::any_of(std::begin(kSubcommands), std::end(kSubcommands),
                       [&](const Subcommand& s) { return word == s.name; });
}

// An integer on the command line is decimal digits, with a '-' only for the
// range check to refuse: CLI11 alone read "010" as octal 8 and took "0x40",
// "+64", " 64" and "1e2". Leading zeros are dropped, so "010" is ten.
const CLI::Validator kDecimalInteger(
    [](std::string& text) {
        const bool negative = text.starts_with('-');
        const std::string_view digits = std::string_view(text).substr(negative ? 1 : 0);
        if (digits.empty() || !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
            return "expected a whole number in decimal digits, found \"" + text.substr(0, 40) + "\"";
        const std::size_t first = std::min(digits.find_first_not_of('0'), digits.size() - 1);
        text = (negative ? "-" : "") + std::string(digits.substr(first));
        return std::string();
    },
    "", "decimal");

// A float the renderer can use: finite and at least `min` (more when `strictly`);
// NaN would silently switch a feature off, and a bound prints as written.
CLI::Validator finiteNumber(float min, bool strictly) {
    const std::string bound = std::string(strictly ? "> " : ">= ") + (min == 0.0f ? "0" : std::to_string(min));
    return CLI::Validator(
        [min, strictly, bound](const std::string& text) {
            float value = 0.0f;
            const bool ok = CLI::detail::lexical_cast(text, value) && std::isfinite(value) &&
                            (strictly ? value > min : value >= min);
            return ok ? std::string() : "expected a finite number " + bound + ", found " + text.substr(0, 40);
        },
        bound, "finite");
}

// How the image is encoded, shared by render and stitch.
void addEncodingOptions(CLI::App* command, int& quality, bool& exrHalf) {
    quality = WriteOptions{}.jpegQuality;
    command->add_option("--quality", quality, "JPEG quality (default " + std::to_string(quality) + ")")
        ->transform(kDecimalInteger)
        ->check(CLI::Range(1, 100));
    command->add_flag("--exr-half", exrHalf, "Write EXR colour channels as half floats (AOVs stay float32)");
}

void addStitchOptions(CLI::App* stitch, StitchArgs& s) {
    stitch->add_option("bands", s.bands, "The bands: .exr files of --tile or --region renders of one scene")
        ->required();
    stitch->add_option("-o,--output", s.output, "Output image, any format render writes (AOVs as render writes them)")
        ->required();
    addEncodingOptions(stitch, s.quality, s.exrHalf);
    stitch->add_flag("-q,--quiet", s.quiet, "Print nothing but errors");
}

void addRenderOptions(CLI::App* render, RenderArgs& r) {
    render->add_option("scene", r.scene, "Scene file (JSON, version 1); - reads standard input")->required();
    render->add_option("-o,--output", r.output, "Output image: .png .jpg .tif .ppm (8-bit sRGB), .exr .hdr (linear float)")
        ->required();
    render->add_option("--width", r.width, "Image width in pixels (overrides the scene)")
        ->transform(kDecimalInteger)
        ->check(CLI::Range(1, kMaxImageSide));
    render->add_option("--height", r.height, "Image height in pixels (overrides the scene)")
        ->transform(kDecimalInteger)
        ->check(CLI::Range(1, kMaxImageSide));
    render->add_option("--max-depth", r.maxDepth,
                       "Depth of the ray tree below the camera ray (reflected and refracted rays)")
        ->transform(kDecimalInteger)
        ->check(CLI::Range(0, kMaxReflectionDepth));
    render->add_option("--samples", r.samples,
                       "Anti-aliasing: each pixel the mean of N x N camera rays (1-" + std::to_string(kMaxSamples) + ")")
        ->transform(kDecimalInteger)
        ->check(CLI::Range(1, kMaxSamples));
    render->add_option("--aa-threshold", r.aaThreshold,
                       "Adaptive anti-aliasing: N x N rays only where a pixel differs from a neighbour by more "
                       "than T in a channel (needs --samples > 1)")
        ->check(finiteNumber(0.0f, false));
    render->add_option("--device", r.device, "Device index or name substring (default: $RAYTRACE_DEVICE, else auto)");
    render->add_option("--triangle", r.triangle, "Triangle test")->check(CLI::IsMember(triangleMethodNames()));
    render->add_option("--sphere", r.sphere, "Sphere test")->check(CLI::IsMember(sphereMethodNames()));
    render->add_option("--cylinder", r.cylinder, "Cylinder test")->check(CLI::IsMember(cylinderMethodNames()));
    render->add_option("--offset", r.offset, "Secondary ray offset")->check(CLI::IsMember(offsetMethodNames()));
    render->add_option("--epsilon", r.epsilon, "Offset distance of the fixed/normal/scaled offsets")
        ->check(finiteNumber(0.0f, true));
    render->add_option("--precision", r.precision, "Intersection precision")->check(CLI::IsMember(precisionNames()));
    addEncodingOptions(render, r.quality, r.exrHalf);
    render->add_option("--threads", r.threads,
                       "CPU threads of a software device such as lavapipe (default: every core this process may "
                       "use); ignored, with a note, on a GPU")
        ->check(CLI::Range(1u, rt::vk::kMaxCpuThreads));
    render->add_option("--tile-pixels", r.tilePixels,
                       "Most pixels per dispatch (whole rows; default " + std::to_string(kDefaultTilePixels) +
                           "); smaller tiles react to Ctrl-C sooner")
        ->transform(kDecimalInteger)
        ->check(CLI::Range(1u, kMaxPixels));
    render->add_option("--accel", r.accel, "Acceleration: auto (BVH from " +
                                           std::to_string(kBvhCrossoverPrimitives) +
                                           " primitives), none (test every primitive), bvh")
        ->check(CLI::IsMember({"auto", "none", "bvh"}));
    render->add_flag("--no-specialize", r.noSpecialize,
                     "Use the general kernel (counts and depth read at run time) instead of one specialized to the scene");
    render->add_flag("-q,--quiet", r.quiet, "Print nothing but errors");
    render->add_flag("--stats", r.stats, "Print rays by kind, time per phase and Mrays/s");
    render->add_option("--stats-json", r.statsJson, "Write the statistics as JSON to this file");
    render->add_option("--aov", r.aovs, "Extra float32 passes: depth,normal,albedo (EXR channels, else NAME.<aov>.exr)")
        ->delimiter(',')
        ->check(CLI::IsMember(aovNames()));
    CLI::Option* region = render->add_option("--region", r.region, "Render only pixels x0,y0,x1,y1 (x1, y1 exclusive)");
    render->add_option("--tile", r.tile, "Render band i of n horizontal bands, i/n with i from 0 (top)")
        ->excludes(region);
    render->add_flag("--continue", r.continueRender,
                     "Render only the rows an interrupted render of the same output did not keep (in .NAME.partial)");
}

}  // namespace

CommandLine parseCommandLine(int argc, char** argv) {
    // A fixed name, so help (and the man page made from it) does not show the build path.
    CLI::App app{"raytrace: a Whitted ray tracer in a Vulkan compute shader (runs on Mesa lavapipe or any GPU)",
                 "raytrace"};
    app.set_version_flag("--version", kVersionText);
    app.require_subcommand(1, 1);

    CommandLine line;
    std::vector<std::pair<Command, CLI::App*>> parsers;
    for (const Subcommand& s : kSubcommands) {
        CLI::App* sub = app.add_subcommand(s.name, s.description);
        parsers.emplace_back(s.command, sub);
        if (s.command == Command::Render) addRenderOptions(sub, line.render);
        if (s.command == Command::Stitch) addStitchOptions(sub, line.stitch);
        if (s.command == Command::Validate || s.command == Command::Info)
            sub->add_option("scene", line.sceneFile, "Scene file; - reads standard input")->required();
        if (s.command != Command::Devices && s.command != Command::Stitch)
            sub->add_option("--allow-read", line.allowRead,
                            "Let the scene read files under DIR too (repeatable; also $RAYTRACE_ALLOW_READ, a "
                            "colon-separated list); by default it reads only under its own folder")
                ->type_name("DIR");
    }

    try {
        app.parse(argc, argv);
    } catch (const CLI::Success& e) {  // --help, --help-all, --version
        line.printedExitCode = app.exit(e);
        return line;
    } catch (const CLI::ParseError& e) {
        // CLI11 reports a misspelt command as a missing one; name it instead.
        if (argc > 1 && argv[1][0] != '-' && !isSubcommand(argv[1]))
            throw InputError(std::string("unknown command \"") + argv[1] + "\"; expected " + subcommandList() +
                             " (see raytrace --help)");
        throw InputError(std::string(e.what()) + " (see raytrace --help)");
    }
    for (const auto& [command, parser] : parsers)
        if (parser->parsed()) line.command = command;
    return line;
}

}  // namespace rt
