// raytrace: the command line. Exit codes: 0 success, 2 for every problem found
// before rendering starts (usage, scene, output path), 1 for failures during
// or after rendering (device, memory, write), 128 + the signal when stopped by
// SIGHUP (129), SIGINT (130) or SIGTERM (143).
#include <algorithm>
#include <atomic>
#include <cmath>
#include <chrono>
#include <csignal>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <new>
#include <string>

#include <unistd.h>

#include <CLI/CLI.hpp>

#include "aov_files.h"
#include "check.h"
#include "context.h"
#include "gpu_scene.h"
#include "image.h"
#include "image_module.h"
#include "methods.h"
#include "preflight.h"
#include "progress.h"
#include "render_report.h"
#include "render_window.h"
#include "renderer.h"
#include "scene_info.h"
#include "scene_loader.h"
#include "source_date.h"
#include "temp_files.h"

namespace {

constexpr int kExitOk = 0;
constexpr int kExitRuntime = 1;
constexpr int kExitUsage = 2;
constexpr const char* kVersion = "raytrace 0.1.0";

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
    _exit(128 + signal);
}

void installStopSignalHandlers() {
    struct sigaction action {};
    action.sa_handler = onStopSignal;
    sigemptyset(&action.sa_mask);
    for (int signal : {SIGHUP, SIGINT, SIGTERM}) sigaction(signal, &action, nullptr);
}

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

int fail(int code, const std::string& message) {
    std::cerr << "error: " << message << "\n";
    return code;
}

struct RenderArgs {
    std::string scene;
    std::string output;
    std::optional<int> width, height, maxDepth;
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

// A preference no device matches is the user's mistake, found before
// rendering: reported like a usage error rather than a device failure.
std::optional<std::string> unmatchedDevicePreference(const std::string& preference) {
    if (preference.empty()) return std::nullopt;
    VkInstance instance = rt::vk::createInstance(false, nullptr);
    std::vector<rt::vk::DeviceInfo> devices = rt::vk::listDevices(instance);
    vkDestroyInstance(instance, nullptr);
    std::string reason;
    // No device at all is a missing driver, not a usage mistake: exit 1 later.
    if (devices.empty() || rt::vk::chooseDevice(devices, preference, reason)) return std::nullopt;
    return reason.find("raytrace devices") == std::string::npos ? reason + " (see `raytrace devices`)" : reason;
}

bool validationRequested() {
    const char* env = std::getenv("RAYTRACE_VALIDATION");
    return env && std::string(env) == "1";
}

// Command-line values override the scene's after the scene itself validated.
void applyOverrides(const RenderArgs& a, rt::Scene& scene) {
    if (a.width) scene.render.width = *a.width;
    if (a.height) scene.render.height = *a.height;
    if (a.maxDepth) scene.render.maxDepth = *a.maxDepth;
    if (a.triangle) scene.methods.triangle = *rt::parseTriangleMethod(*a.triangle);
    if (a.sphere) scene.methods.sphere = *rt::parseSphereMethod(*a.sphere);
    if (a.cylinder) scene.methods.cylinder = *rt::parseCylinderMethod(*a.cylinder);
    if (a.offset) scene.methods.offset = *rt::parseOffsetMethod(*a.offset);
    if (a.precision) scene.methods.precision = *rt::parsePrecision(*a.precision);
    if (a.epsilon) scene.methods.epsilon = *a.epsilon;
}

// The scene file as messages name it.
std::string sceneName(const std::string& path) { return path == "-" ? "<stdin>" : path; }

// The window to render: --region, --tile or the whole image.
std::optional<rt::vk::Region> renderWindow(const RenderArgs& a, const rt::Scene& scene, std::string& error) {
    uint32_t width = uint32_t(scene.render.width), height = uint32_t(scene.render.height);
    if (!a.region.empty()) return rt::parseRegion(a.region, width, height, error);
    if (!a.tile.empty()) return rt::parseTile(a.tile, width, height, error);
    return rt::vk::Region{0, 0, width, height};
}

int runRender(const RenderArgs& a) {
    auto start = Clock::now();
    rt::RenderReport report;
    report.sceneFile = sceneName(a.scene);
    report.outputFile = a.output;
    // Installed first, so a signal during loading or device start-up also ends
    // cleanly at the first tile instead of killing the process.
    installStopSignalHandlers();
    const rt::AovSelection aovs = rt::aovSelection(a.aovs);

    // 1. Everything that can be checked before rendering: output path, scene, window, device name.
    if (auto problem = rt::checkOutputPath(a.output)) return fail(kExitUsage, *problem);
    const rt::SourceDate sourceDate = rt::sourceDateEpoch();
    if (!sourceDate.problem.empty()) return fail(kExitUsage, sourceDate.problem);
    for (const std::filesystem::path& sidecar : rt::aovSidecarPaths(a.output, aovs))
        if (auto problem = rt::checkOutputPath(sidecar)) return fail(kExitUsage, *problem);
    // The device is created on a thread while the scene loads and packs.
    const std::string preference = devicePreference(a.device);
    rt::vk::PendingContext pendingContext({preference, validationRequested()});
    rt::LoadedScene loaded;
    try {
        loaded = rt::loadSceneFile(a.scene);
    } catch (const rt::SceneError& e) {
        return fail(kExitUsage, e.what());
    }
    for (const std::string& w : loaded.warnings)
        if (!a.quiet) std::cerr << "warning: " << w << "\n";
    rt::Scene& scene = loaded.scene;
    applyOverrides(a, scene);
    std::string windowError;
    std::optional<rt::vk::Region> window = renderWindow(a, scene, windowError);
    if (!window) return fail(kExitUsage, windowError);
    report.times.load = secondsSince(start);
    try {
        if (auto unmatched = unmatchedDevicePreference(preference)) return fail(kExitUsage, *unmatched);
    } catch (const std::exception& e) {
        return fail(kExitRuntime, e.what());
    }

    // 2. Scene -> GPU arrays and specialization constants.
    auto phase = Clock::now();
    rt::PackOptions packOptions;
    packOptions.countRays = a.stats || !a.statsJson.empty();
    packOptions.accel = a.accel == "bvh" ? rt::Accel::Bvh : a.accel == "none" ? rt::Accel::None : rt::Accel::Auto;
    packOptions.specialize = !a.noSpecialize;
    packOptions.writeAovs = aovs.any();
    rt::GpuScene gpuScene = rt::packScene(scene, packOptions);
    report.width = window->width();
    report.height = window->height();
    report.fullWidth = gpuScene.width;
    report.fullHeight = gpuScene.height;
    report.region = *window;
    report.specialization = rt::describeSpecialization(gpuScene);
    report.times.pack = secondsSince(phase);
    report.times.bvhBuild = gpuScene.bvhBuildSeconds;
    // Host memory before any device exists: no device's limits can make the plan bigger.
    rt::BufferPlan unlimited =
        rt::planBuffers(gpuScene, window->width(), window->height(), a.tilePixels, rt::kUnlimitedDevice);
    rt::MemoryEstimate memory = rt::estimateRenderMemory(unlimited, rt::isFloatFormat(a.output), aovs.any());
    if (auto problem = rt::checkHostMemory(memory, rt::availableHostMemory())) return fail(kExitUsage, *problem);

    // 3. Device, render, write.
    rt::vk::Context ctx;
    std::future<rt::ImageModule> imageModule;
    rt::Progress progress = rt::startProgress(a.quiet);
    try {
        ctx = pendingContext.get();
        report.times.device = pendingContext.creationSeconds();
        // Only now: dlopen holds the dynamic linker's lock, so loading OpenImageIO
        // earlier would hold up the Vulkan driver's own load. It overlaps the
        // pipeline compile and the render instead.
        std::vector<std::filesystem::path> outputs = rt::aovSidecarPaths(a.output, aovs);
        outputs.push_back(a.output);
        if (rt::needsImageModule(outputs)) imageModule = rt::loadImageModuleAsync();
        report.device = &ctx.info;

        rt::vk::RenderOptions options;
        options.region = *window;
        options.cancel = &gCancel;
        options.maxTilePixels = a.tilePixels;
        options.onProgress = [&](double fraction) { rt::updateProgress(progress, fraction); };
        // Every buffer within this device's limits, or refused before rendering.
        if (auto problem = rt::vk::planRender(ctx, gpuScene, options).problem) {
            rt::vk::destroyContext(ctx);
            return fail(kExitUsage, *problem);
        }
        rt::AovImages aovImages;
        rt::Image image = rt::vk::render(ctx, gpuScene, options, report.stats, &aovImages);
        rt::finishProgress(progress);

        phase = Clock::now();
        rt::WriteOptions writeOptions;
        writeOptions.jpegQuality = a.quality;
        writeOptions.exrHalf = a.exrHalf;
        writeOptions.software = kVersion;
        // With $SOURCE_DATE_EPOCH nothing that varies from run to run goes into the metadata.
        writeOptions.description = rt::imageDescription(
            report, sourceDate.epoch ? std::nullopt : std::optional<double>(secondsSince(start)));
        writeOptions.dateTime = rt::exifDateTime(sourceDate.epoch.value_or(std::time(nullptr)));
        std::optional<rt::ImageModule> module;
        if (imageModule.valid()) module = imageModule.get();
        rt::writeImageFiles(rt::outputFiles(a.output, image, aovImages, aovs, writeOptions), writeOptions,
                            module ? &*module : nullptr);
        report.times.write = secondsSince(phase);
    } catch (const rt::vk::RenderCancelled&) {
        rt::finishProgress(progress);
        rt::vk::destroyContext(ctx);
        return fail(128 + gStopSignal.load(), "interrupted; no image written");
    } catch (const std::exception& e) {
        rt::finishProgress(progress);
        rt::vk::destroyContext(ctx);
        return fail(kExitRuntime, e.what());
    }
    report.times.total = secondsSince(start);

    if (!a.quiet) std::cerr << rt::summaryLine(report) << "\n";
    if (a.stats) std::cout << rt::statsText(report);
    int code = kExitOk;
    try {
        if (!a.statsJson.empty()) rt::writeStatsJson(a.statsJson, report);
    } catch (const std::exception& e) {
        code = fail(kExitRuntime, e.what());
    }
    rt::vk::destroyContext(ctx);
    uint32_t validationMessages = rt::vk::validationMessageCount();
    if (validationMessages > 0)
        code = fail(kExitRuntime, "Vulkan validation reported " + std::to_string(validationMessages) + " message(s)");
    return code;
}

// validate and info: load and check a scene, no device needed.
int runSceneCommand(const std::string& file, bool info) {
    rt::LoadedScene loaded;
    try {
        loaded = rt::loadSceneFile(file);
    } catch (const rt::SceneError& e) {
        return fail(kExitUsage, e.what());
    }
    for (const std::string& w : loaded.warnings) std::cerr << "warning: " << w << "\n";
    if (info) std::cout << rt::sceneInfoText(sceneName(file), loaded.scene);
    else std::cout << sceneName(file) << ": ok" << (loaded.warnings.empty() ? "" : " (with warnings)") << "\n";
    return kExitOk;
}

int runDevices() {
    try {
        VkInstance instance = rt::vk::createInstance(false, nullptr);
        std::vector<rt::vk::DeviceInfo> devices = rt::vk::listDevices(instance);
        vkDestroyInstance(instance, nullptr);
        std::string reason;
        auto chosen = rt::vk::chooseDevice(devices, devicePreference(""), reason);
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
    } catch (const std::exception& e) {
        return fail(kExitRuntime, e.what());
    }
    return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
    // A fixed name, so help (and the man page made from it) does not show the build path.
    CLI::App app{"raytrace: a Whitted ray tracer in a Vulkan compute shader (runs on Mesa lavapipe or any GPU)",
                 "raytrace"};
    app.set_version_flag("--version", kVersion);
    app.require_subcommand(1, 1);

    RenderArgs r;
    CLI::App* render = app.add_subcommand("render", "Render a scene file to an image");
    render->add_option("scene", r.scene, "Scene file (JSON, version 1); - reads standard input")->required();
    render->add_option("-o,--output", r.output, "Output image: .png .jpg .tif .ppm (8-bit sRGB), .exr .hdr (linear float)")
        ->required();
    render->add_option("--width", r.width, "Image width in pixels (overrides the scene)")->check(CLI::Range(1, 16384));
    render->add_option("--height", r.height, "Image height in pixels (overrides the scene)")->check(CLI::Range(1, 16384));
    render->add_option("--max-depth", r.maxDepth, "Reflection bounces after the primary hit")->check(CLI::Range(0, 64));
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
        ->check(CLI::Range(1u, 1u << 28));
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
    try {  // running out of memory anywhere is a failure with a message, not an abort
        if (render->parsed()) return runRender(r);
        if (validate->parsed()) return runSceneCommand(sceneFile, false);
        if (info->parsed()) return runSceneCommand(sceneFile, true);
        return runDevices();
    } catch (const std::bad_alloc&) {
        return fail(kExitRuntime, "out of memory");
    }
}
