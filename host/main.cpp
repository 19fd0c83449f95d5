// raytrace: the command line. main parses the arguments, runs one command and
// turns the error kinds every layer throws (error.h) into the exit code, in one
// place (exitCodeOf): 0 success, 2 for every problem found before rendering
// starts (usage, scene, output path), 1 for failures during or after rendering
// (device, memory, write), 128 + the signal when stopped by SIGHUP (129),
// SIGINT (130) or SIGTERM (143).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <future>
#include <iostream>
#include <new>
#include <string>
#include <string_view>

#include <unistd.h>

#include <CLI/CLI.hpp>

#include "aov_files.h"
#include "context.h"
#include "error.h"
#include "gpu_scene.h"
#include "image.h"
#include "image_module.h"
#include "methods.h"
#include "output_clash.h"
#include "preflight.h"
#include "progress.h"
#include "render_report.h"
#include "render_window.h"
#include "antialias.h"
#include "renderer.h"
#include "scene_info.h"
#include "scene_loader.h"
#include "source_date.h"
#include "temp_files.h"
#include "version.h"

namespace {

constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;
constexpr int kExitUsage = 2;

std::atomic<bool> gCancel{false};
std::atomic<int> gStopSignal{0};  // the first SIGHUP, SIGINT or SIGTERM received

// The first stop signal asks for a clean stop between tiles; the render then
// ends with exit 128 + that signal. A second one ends the process at once
// (stuck in a tile, or writing), removing the temporary files it created, with
// 128 + the second signal. Async-signal-safe calls only: unlink and _exit.
extern "C" void onStopSignal(int signal) {
    int none = 0;
    if (gStopSignal.compare_exchange_strong(none, signal)) {
        gCancel = true;
        return;
    }
    rt::unlinkTempFiles();
    static const char kStopped[] = "error: interrupted again; stopped at once, no partial file left\n";
    [[maybe_unused]] const ssize_t written = ::write(STDERR_FILENO, kStopped, sizeof kStopped - 1);
    _exit(128 + signal);
}

void installStopSignalHandlers() {
    struct sigaction action {};
    action.sa_handler = onStopSignal;
    sigemptyset(&action.sa_mask);
    for (int signal : {SIGHUP, SIGINT, SIGTERM}) sigaction(signal, &action, nullptr);
}

// A file-size limit (ulimit -f) raises SIGXFSZ, which kills the process and
// leaves the temporary; ignored, the write fails with EFBIG and the writer's
// own error path removes it (exit 1, the old file intact).
void ignoreFileSizeSignal() { std::signal(SIGXFSZ, SIG_IGN); }

// Whatever went to standard output must have arrived: a full or closed one is a failure.
void flushStandardOutput() {
    std::cout.flush();
    if (std::fflush(stdout) != 0 || std::ferror(stdout) || !std::cout)
        throw rt::FailureError(std::string("cannot write to standard output: ") + std::strerror(errno));
}

int exitCodeOf(const rt::Error& error) {
    switch (error.kind()) {
        case rt::ErrorKind::Input: return kExitUsage;
        case rt::ErrorKind::Failure: return kExitFailure;
        case rt::ErrorKind::Cancelled: return 128 + gStopSignal.load();
    }
    return kExitFailure;
}

int fail(int code, const std::string& message) {
    std::cerr << "error: " << message << "\n";
    return code;
}

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

struct RenderArgs {
    std::string scene;
    std::string output;
    std::optional<int> width, height, maxDepth, samples;
    std::optional<float> aaThreshold;
    std::string device;
    std::optional<std::string> triangle, sphere, cylinder, offset, precision;
    std::optional<float> epsilon;
    int quality = 95;
    uint32_t tilePixels = 0;  // 0 = the renderer's default
    bool exrHalf = false;
    bool quiet = false;
    bool stats = false;
    std::string statsJson;
    std::string accel = "auto";
    bool noSpecialize = false;
    std::vector<std::string> aovs;
    std::string region, tile;
};

// The device preference: --device, else $RAYTRACE_DEVICE, else automatic.
std::string devicePreference(const std::string& flag) {
    if (!flag.empty()) return flag;
    const char* env = std::getenv("RAYTRACE_DEVICE");
    return env ? env : "";
}

bool validationRequested() {
    const char* env = std::getenv("RAYTRACE_VALIDATION");
    if (env == nullptr || std::string_view(env) == "0") return false;
    if (std::string_view(env) == "1") return true;
    throw rt::InputError("$RAYTRACE_VALIDATION is \"" + std::string(std::string_view(env).substr(0, 40)) +
                         "\"; expected 0 or 1");
}

// The scene file as messages name it.
std::string sceneName(const std::string& path) { return path == "-" ? "<stdin>" : path; }

// Command-line values override the scene's after the scene itself validated.
void applyOverrides(const RenderArgs& a, rt::Scene& scene) {
    if (a.width) scene.render.width = *a.width;
    if (a.height) scene.render.height = *a.height;
    if (a.maxDepth) scene.render.maxDepth = *a.maxDepth;
    if (a.samples) scene.render.samples = *a.samples;
    if (a.aaThreshold) scene.render.aaThreshold = *a.aaThreshold;
    if (a.triangle) scene.methods.triangle = *rt::parseTriangleMethod(*a.triangle);
    if (a.sphere) scene.methods.sphere = *rt::parseSphereMethod(*a.sphere);
    if (a.cylinder) scene.methods.cylinder = *rt::parseCylinderMethod(*a.cylinder);
    if (a.offset) scene.methods.offset = *rt::parseOffsetMethod(*a.offset);
    if (a.precision) scene.methods.precision = *rt::parsePrecision(*a.precision);
    if (a.epsilon) scene.methods.epsilon = *a.epsilon;
}

// The render command's steps, in the order runRender takes them.

// Every file the render will write, named as messages name it.
std::vector<rt::NamedOutput> outputsOf(const RenderArgs& a, const rt::AovSelection& aovs) {
    std::vector<rt::NamedOutput> outputs{{a.output, "--output " + a.output}};
    for (const std::filesystem::path& sidecar : rt::aovSidecarPaths(a.output, aovs))
        outputs.push_back({sidecar, "AOV file " + sidecar.string()});
    if (!a.statsJson.empty()) outputs.push_back({a.statsJson, "--stats-json " + a.statsJson});
    return outputs;
}

// Every file the render will write must be writable before any work starts.
void checkOutputs(const RenderArgs& a, const rt::AovSelection& aovs) {
    rt::checkOutputPath(a.output);
    for (const std::filesystem::path& sidecar : rt::aovSidecarPaths(a.output, aovs)) rt::checkOutputPath(sidecar);
    if (!a.statsJson.empty()) rt::checkWritablePath(a.statsJson);
}

// The scene file, validated, with the command line's overrides applied; no
// output may be one of the files it read.
rt::Scene loadScene(const RenderArgs& a, const rt::AovSelection& aovs) {
    rt::LoadedScene loaded = rt::loadSceneFile(a.scene);
    rt::refuseClashingOutputs(outputsOf(a, aovs), loaded.inputs);
    for (const std::string& w : loaded.warnings)
        if (!a.quiet) std::cerr << "warning: " << w << "\n";
    applyOverrides(a, loaded.scene);
    const rt::RenderSettings& r = loaded.scene.render;
    if (r.aaThreshold && r.samples == 1)
        throw rt::InputError("--aa-threshold / render.aa_threshold needs samples > 1 (--samples N or render.samples)");
    if (auto unbounded = rt::unboundedRayTree(loaded.scene)) throw rt::InputError(sceneName(a.scene) + ": " + *unbounded);
    return std::move(loaded.scene);
}

// The window to render: --region, --tile or the whole image.
rt::vk::Region renderWindow(const RenderArgs& a, const rt::Scene& scene) {
    uint32_t width = uint32_t(scene.render.width), height = uint32_t(scene.render.height);
    if (!a.region.empty()) return rt::parseRegion(a.region, width, height);
    if (!a.tile.empty()) return rt::parseTile(a.tile, width, height);
    return rt::vk::Region{0, 0, width, height};
}

// Scene -> GPU arrays and specialization constants, as the flags ask.
rt::GpuScene packForGpu(const RenderArgs& a, const rt::Scene& scene, bool writeAovs) {
    rt::PackOptions options;
    options.countRays = a.stats || !a.statsJson.empty();
    options.accel = a.accel == "bvh" ? rt::Accel::Bvh : a.accel == "none" ? rt::Accel::None : rt::Accel::Auto;
    options.specialize = !a.noSpecialize;
    options.writeAovs = writeAovs;
    return rt::packScene(scene, options);
}

// Host memory before any device exists: no device's limits can make the plan bigger.
void preflightHostMemory(const RenderArgs& a, const rt::GpuScene& gpuScene, const rt::vk::Region& window,
                         bool writeAovs) {
    rt::BufferPlan unlimited =
        rt::planBuffers(gpuScene, window.width(), window.height(), a.tilePixels, rt::kUnlimitedDevice);
    rt::MemoryEstimate memory = rt::estimateRenderMemory(unlimited, rt::isFloatFormat(a.output), writeAovs);
    rt::checkHostMemory(memory, rt::availableHostMemory());
}

// OpenImageIO's encoder module, when a file needs it, loading while the
// device renders. Only now: dlopen holds the dynamic linker's lock, so loading
// it earlier would hold up the Vulkan driver's own load.
bool needsImageModule(const RenderArgs& a, const rt::AovSelection& aovs) {
    std::vector<std::filesystem::path> outputs = rt::aovSidecarPaths(a.output, aovs);
    outputs.push_back(a.output);
    return rt::needsImageModule(outputs);
}

std::future<rt::ImageModule> loadImageModuleIfNeeded(const RenderArgs& a, const rt::AovSelection& aovs) {
    return needsImageModule(a, aovs) ? rt::loadImageModuleAsync() : std::future<rt::ImageModule>();
}

// The render on the device, feeding the progress display. The plan is checked
// against this device's limits first: what it cannot hold is refused before
// anything renders.
rt::Image renderOnDevice(const RenderArgs& a, const rt::vk::Context& ctx, const rt::GpuScene& gpuScene,
                         const rt::vk::Region& window, const rt::vk::Sampling& sampling, rt::vk::RenderStats& stats,
                         rt::AovImages& aovImages) {
    rt::Progress progress = rt::startProgress(a.quiet);
    struct FinishProgress {  // on every way out, so that an error starts on a fresh line
        rt::Progress& progress;
        ~FinishProgress() { rt::finishProgress(progress); }
    } finish{progress};
    rt::vk::RenderOptions options;
    options.region = window;
    options.cancel = &gCancel;
    options.maxTilePixels = a.tilePixels;
    options.countProgress = rt::progressCountsWithinTiles(progress);
    options.onProgress = [&](double fraction) { rt::updateProgress(progress, fraction); };
    // An adaptive render's first pass, which plans the most pixels per tile, has one ray per pixel.
    rt::vk::RenderOptions planned = options;
    planned.samples = sampling.threshold ? 1 : sampling.samples;
    if (auto problem = rt::vk::planRender(ctx, gpuScene, planned).problem) throw rt::InputError(*problem);
    return rt::vk::renderSampled(ctx, gpuScene, options, sampling, stats, &aovImages);
}

// The image and its AOV files, all or none.
void writeOutputs(const RenderArgs& a, const rt::Image& image, const rt::AovImages& aovImages,
                  const rt::AovSelection& aovs, const std::string& description, const std::string& dateTime,
                  std::future<rt::ImageModule>& imageModule) {
    rt::WriteOptions options;
    options.jpegQuality = a.quality;
    options.exrHalf = a.exrHalf;
    options.software = rt::kVersionText;
    options.description = description;
    options.dateTime = dateTime;
    std::optional<rt::ImageModule> module;
    if (imageModule.valid()) module = imageModule.get();
    rt::writeImageFiles(rt::outputFiles(a.output, image, aovImages, aovs, options), options,
                        module ? &*module : nullptr);
}

// The summary line, --stats and --stats-json.
void reportRender(const RenderArgs& a, const rt::RenderReport& report) {
    if (!a.quiet) std::cerr << rt::summaryLine(report) << "\n";
    if (a.stats) std::cout << rt::statsText(report);
    if (!a.statsJson.empty()) rt::writeStatsJson(a.statsJson, report);
}

// Validation messages are counted until the device is gone; any is a failure.
void checkValidationMessages() {
    uint32_t count = rt::vk::validationMessageCount();
    if (count > 0) throw rt::FailureError("Vulkan validation reported " + std::to_string(count) + " message(s)");
}

void runRender(const RenderArgs& a) {
    const auto start = Clock::now();
    // Installed first, so a signal during loading or device start-up also ends
    // cleanly at the first tile instead of killing the process.
    installStopSignalHandlers();
    const rt::AovSelection aovs = rt::aovSelection(a.aovs);
    rt::RenderReport report;
    report.sceneFile = sceneName(a.scene);
    report.outputFile = a.output;

    // Load: everything that can be checked before rendering, while the device starts on its thread.
    // Under an address-space cap one step at a time, each with its room checked (preflight.h).
    checkOutputs(a, aovs);
    const std::optional<int64_t> sourceDate = rt::sourceDateEpoch();
    const bool capped = rt::addressSpaceCapped();
    if (capped) rt::requireAddressSpace(rt::deviceCreationAddressSpace(), "creating the Vulkan device");
    rt::vk::PendingContext device({devicePreference(a.device), validationRequested()});
    if (capped) device.get();
    const rt::Scene scene = loadScene(a, aovs);
    const rt::vk::Region window = renderWindow(a, scene);
    report.times.load = secondsSince(start);
    device.waitForDeviceChoice();

    // Plan: the packed scene and the host memory it needs.
    auto phase = Clock::now();
    const rt::GpuScene gpuScene = packForGpu(a, scene, aovs.any());
    report.width = window.width();
    report.height = window.height();
    report.fullWidth = gpuScene.width;
    report.fullHeight = gpuScene.height;
    report.region = window;
    report.specialization = rt::describeSpecialization(gpuScene);
    report.times.pack = secondsSince(phase);
    report.times.bvhBuild = gpuScene.bvhBuildSeconds;
    preflightHostMemory(a, gpuScene, window, aovs.any());

    // Render.
    const rt::vk::Context& ctx = device.get();
    report.times.device = device.creationSeconds();
    report.device = &ctx.info;
    if (capped)
        rt::requireAddressSpace(rt::kCompileAddressSpace + (needsImageModule(a, aovs) ? rt::kImageModuleAddressSpace : 0),
                                "compiling the kernel and writing the image");
    std::future<rt::ImageModule> imageModule = loadImageModuleIfNeeded(a, aovs);
    if (capped && imageModule.valid()) imageModule.wait();
    rt::AovImages aovImages;
    const rt::vk::Sampling sampling{uint32_t(scene.render.samples), scene.render.aaThreshold};
    const rt::Image image = renderOnDevice(a, ctx, gpuScene, window, sampling, report.stats, aovImages);

    // Write, then report.
    phase = Clock::now();
    // With $SOURCE_DATE_EPOCH nothing that varies from run to run goes into the metadata.
    const std::string description =
        rt::imageDescription(report, sourceDate ? std::nullopt : std::optional<double>(secondsSince(start)));
    writeOutputs(a, image, aovImages, aovs, description, rt::exifDateTime(sourceDate.value_or(std::time(nullptr))),
                 imageModule);
    report.times.write = secondsSince(phase);
    report.times.total = secondsSince(start);
    reportRender(a, report);
    device.destroy();
    checkValidationMessages();
}

// validate and info: load and check a scene, no device needed.
void runSceneCommand(const std::string& file, bool info) {
    rt::LoadedScene loaded = rt::loadSceneFile(file);
    for (const std::string& w : loaded.warnings) std::cerr << "warning: " << w << "\n";
    if (info) std::cout << rt::sceneInfoText(sceneName(file), loaded.scene);
    else std::cout << sceneName(file) << ": ok" << (loaded.warnings.empty() ? "" : " (with warnings)") << "\n";
}

// The device a render would choose, if any, to mark in the list.
std::optional<size_t> defaultDevice(const std::vector<rt::vk::DeviceInfo>& devices) {
    try {
        return rt::vk::chooseDevice(devices, devicePreference(""));
    } catch (const rt::Error&) {
        return std::nullopt;  // the list itself shows why
    }
}

void runDevices() {
    VkInstance instance = rt::vk::createInstance(false, nullptr);
    std::vector<rt::vk::DeviceInfo> devices = rt::vk::listDevices(instance);
    vkDestroyInstance(instance, nullptr);
    std::optional<size_t> chosen = defaultDevice(devices);
    for (const rt::vk::DeviceInfo& d : devices) {
        std::cout << d.index << ": " << d.name << "\n"
                  << "   type:    " << rt::vk::deviceTypeName(d.type) << "\n"
                  << "   driver:  " << d.driver << "\n"
                  << "   vulkan:  " << rt::vk::versionString(d.apiVersion) << "\n"
                  << "   float64: " << (d.hasFloat64 ? "yes" : "no") << "\n"
                  << "   usable:  " << (d.unsuitableReason.empty() ? "yes" : "no: " + d.unsuitableReason)
                  << (chosen && *chosen == d.index ? " (default)" : "") << "\n";
    }
    if (devices.empty()) std::cout << "no Vulkan devices found\n";
}

}  // namespace

int main(int argc, char** argv) {
    // A fixed name, so help (and the man page made from it) does not show the build path.
    CLI::App app{"raytrace: a Whitted ray tracer in a Vulkan compute shader (runs on Mesa lavapipe or any GPU)",
                 "raytrace"};
    app.set_version_flag("--version", rt::kVersionText);
    app.require_subcommand(1, 1);

    RenderArgs r;
    CLI::App* render = app.add_subcommand("render", "Render a scene file to an image");
    render->add_option("scene", r.scene, "Scene file (JSON, version 1); - reads standard input")->required();
    render->add_option("-o,--output", r.output, "Output image: .png .jpg .tif .ppm (8-bit sRGB), .exr .hdr (linear float)")
        ->required();
    render->add_option("--width", r.width, "Image width in pixels (overrides the scene)")
        ->check(CLI::Range(1, rt::kMaxImageSide));
    render->add_option("--height", r.height, "Image height in pixels (overrides the scene)")
        ->check(CLI::Range(1, rt::kMaxImageSide));
    render->add_option("--max-depth", r.maxDepth,
                       "Depth of the ray tree below the camera ray (reflected and refracted rays)")
        ->check(CLI::Range(0, rt::kMaxReflectionDepth));
    render->add_option("--samples", r.samples,
                       "Anti-aliasing: each pixel the mean of N x N camera rays (1-" + std::to_string(rt::kMaxSamples) + ")")
        ->check(CLI::Range(1, rt::kMaxSamples));
    render->add_option("--aa-threshold", r.aaThreshold,
                       "Adaptive anti-aliasing: N x N rays only where a pixel differs from a neighbour by more "
                       "than T in a channel (needs --samples > 1)")
        ->check(CLI::NonNegativeNumber);
    render->add_option("--device", r.device, "Device index or name substring (default: $RAYTRACE_DEVICE, else auto)");
    render->add_option("--triangle", r.triangle, "Triangle test")->check(CLI::IsMember(rt::triangleMethodNames()));
    render->add_option("--sphere", r.sphere, "Sphere test")->check(CLI::IsMember(rt::sphereMethodNames()));
    render->add_option("--cylinder", r.cylinder, "Cylinder test")->check(CLI::IsMember(rt::cylinderMethodNames()));
    render->add_option("--offset", r.offset, "Secondary ray offset")->check(CLI::IsMember(rt::offsetMethodNames()));
    render->add_option("--epsilon", r.epsilon, "Offset distance of the fixed/normal/scaled offsets")
        ->check(CLI::Validator(
            [](const std::string& text) {
                float value = 0.0f;
                return CLI::detail::lexical_cast(text, value) && value > 0.0f && std::isfinite(value)
                           ? std::string()
                           : "expected a number > 0, found " + text;
            },
            "> 0", "positive"));
    render->add_option("--precision", r.precision, "Intersection precision")->check(CLI::IsMember(rt::precisionNames()));
    render->add_option("--quality", r.quality, "JPEG quality (default 95)")->check(CLI::Range(1, 100));
    render->add_option("--tile-pixels", r.tilePixels,
                       "Most pixels per dispatch (whole rows; default " + std::to_string(rt::kDefaultTilePixels) +
                           "); smaller tiles react to Ctrl-C sooner")
        ->check(CLI::Range(1u, rt::kMaxPixels));
    render->add_flag("--exr-half", r.exrHalf, "Write EXR colour channels as half floats (AOVs stay float32)");
    render->add_option("--accel", r.accel, "Acceleration: auto (BVH from " +
                                           std::to_string(rt::kBvhCrossoverPrimitives) +
                                           " primitives), none (test every primitive), bvh")
        ->check(CLI::IsMember({"auto", "none", "bvh"}));
    render->add_flag("--no-specialize", r.noSpecialize,
                     "Use the general kernel (counts and depth read at run time) instead of one specialized to the scene");
    render->add_flag("-q,--quiet", r.quiet, "Print nothing but errors");
    render->add_flag("--stats", r.stats, "Print rays by kind, time per phase and Mrays/s");
    render->add_option("--stats-json", r.statsJson, "Write the statistics as JSON to this file");
    render->add_option("--aov", r.aovs, "Extra float32 passes: depth,normal,albedo (EXR channels, else NAME.<aov>.exr)")
        ->delimiter(',')
        ->check(CLI::IsMember(rt::aovNames()));
    CLI::Option* region = render->add_option("--region", r.region, "Render only pixels x0,y0,x1,y1 (x1, y1 exclusive)");
    render->add_option("--tile", r.tile, "Render band i of n horizontal bands, i/n with i from 0 (top)")
        ->excludes(region);

    app.add_subcommand("devices", "List Vulkan devices and whether the renderer can use them");
    std::string sceneFile;
    CLI::App* validate = app.add_subcommand("validate", "Check a scene file without rendering (exit 0 and \"ok\", or 2)");
    validate->add_option("scene", sceneFile, "Scene file; - reads standard input")->required();
    CLI::App* info = app.add_subcommand("info", "Print a scene's primitive, light and material counts and bounds");
    info->add_option("scene", sceneFile, "Scene file; - reads standard input")->required();
    std::vector<std::filesystem::path> allowRead;
    for (CLI::App* command : {render, validate, info})
        command->add_option("--allow-read", allowRead,
                            "Let the scene read files under DIR too (repeatable; also $RAYTRACE_ALLOW_READ, a "
                            "colon-separated list); by default it reads only under its own folder")
            ->type_name("DIR");

    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        // CLI11 reports a misspelt command as a missing one; name it instead.
        const std::vector<std::string> commands{"render", "validate", "info", "devices"};
        if (argc > 1 && argv[1][0] != '-' &&
            std::find(commands.begin(), commands.end(), argv[1]) == commands.end())
            return fail(kExitUsage, std::string("unknown command \"") + argv[1] +
                                        "\"; expected render, validate, info or devices (see raytrace --help)");
        return fail(kExitUsage, std::string(e.what()) + " (see raytrace --help)");
    }
    try {
        ignoreFileSizeSignal();
        rt::allowReadsUnder(allowRead);
        if (render->parsed()) runRender(r);
        else if (validate->parsed()) runSceneCommand(sceneFile, false);
        else if (info->parsed()) runSceneCommand(sceneFile, true);
        else runDevices();
        flushStandardOutput();
        return kExitOk;
    } catch (const rt::Error& e) {
        return fail(exitCodeOf(e), e.kind() == rt::ErrorKind::Cancelled ? "interrupted; no image written" : e.what());
    } catch (const std::bad_alloc&) {  // running out of memory anywhere is a failure with a message, not an abort
        return fail(kExitFailure, "out of memory");
    } catch (const std::exception& e) {
        return fail(kExitFailure, e.what());
    }
}
