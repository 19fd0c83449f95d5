// raytrace: the command line. main parses the arguments, runs one command and
// turns the error kinds every layer throws into the exit code with error.h's
// exitCodeOf (the codes: docs/cli.md, "Exit codes").
#include <atomic>
#include <chrono>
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

#include "aov_files.h"
#include "atomic_write.h"
#include "band_identity.h"
#include "cli_options.h"
#include "context.h"
#include "cpu_threads.h"
#include "driver_facts.h"
#include "error.h"
#include "gpu_scene.h"
#include "image.h"
#include "image_module.h"
#include "kernel_cache.h"
#include "kept_tiles.h"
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
#include "stitch.h"
#include "stopwatch.h"
#include "temp_files.h"
#include "version.h"

namespace {

using rt::Clock;
using rt::secondsSince;

std::atomic<bool> gCancel{false};
std::atomic<int> gStopSignal{0};  // the first SIGHUP, SIGINT or SIGTERM received
std::atomic<bool> gOutputsCommitted{false};  // a render's files are all in place

// The first stop signal asks for a clean stop between tiles; the render then
// ends with exit 128 + that signal. A second one ends the process at once
// (stuck in a tile, or writing), removing the temporary files it created, with
// 128 + the second signal, unless the files are being or have been put in
// place. Async-signal-safe calls only: unlink and _exit.
extern "C" void onStopSignal(int signal) {
    int none = 0;
    if (gStopSignal.compare_exchange_strong(none, signal)) {
        gCancel = true;
        return;
    }
    // Files being renamed into place, or a successful run's files all in
    // place: ending now would leave a set half committed, or exit non-zero
    // beside new output; the little that remains finishes instead.
    if (rt::committing() || gOutputsCommitted) return;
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

int fail(int code, const std::string& message) {
    std::cerr << "error: " << message << "\n";
    return code;
}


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
void applyOverrides(const rt::RenderArgs& a, rt::Scene& scene) {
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
std::vector<rt::NamedOutput> outputsOf(const rt::RenderArgs& a, const rt::AovSelection& aovs) {
    std::vector<rt::NamedOutput> outputs{{a.output, "--output " + a.output}};
    for (const std::filesystem::path& sidecar : rt::aovSidecarPaths(a.output, aovs))
        outputs.push_back({sidecar, "AOV file " + sidecar.string()});
    if (!a.statsJson.empty()) outputs.push_back({a.statsJson, "--stats-json " + a.statsJson});
    return outputs;
}

// Every file the render will write must be writable before any work starts.
void checkOutputs(const rt::RenderArgs& a, const rt::AovSelection& aovs) {
    rt::checkOutputPath(a.output);
    for (const std::filesystem::path& sidecar : rt::aovSidecarPaths(a.output, aovs)) rt::checkOutputPath(sidecar);
    if (!a.statsJson.empty()) rt::checkWritablePath(a.statsJson);
}

// The scene file, validated, with the command line's overrides applied; no
// output may be one of the files it read.
rt::Scene loadScene(const rt::RenderArgs& a, const rt::AovSelection& aovs) {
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
rt::PixelRect renderWindow(const rt::RenderArgs& a, const rt::Scene& scene) {
    uint32_t width = uint32_t(scene.render.width), height = uint32_t(scene.render.height);
    if (!a.region.empty()) return rt::parseRegion(a.region, width, height);
    if (!a.tile.empty()) return rt::parseTile(a.tile, width, height);
    return rt::PixelRect{0, 0, width, height};
}

// Scene -> GPU arrays and specialization constants, as the flags ask.
rt::GpuScene packForGpu(const rt::RenderArgs& a, const rt::Scene& scene, bool writeAovs) {
    rt::PackOptions options;
    options.countRays = a.stats || !a.statsJson.empty();
    options.accel = a.accel == "bvh" ? rt::Accel::Bvh : a.accel == "none" ? rt::Accel::None : rt::Accel::Auto;
    options.specialize = !a.noSpecialize;
    options.writeAovs = writeAovs;
    return rt::packScene(scene, options);
}

// Host memory before any device exists: no device's limits can make the plan bigger.
void preflightHostMemory(const rt::RenderArgs& a, const rt::GpuScene& gpuScene, const rt::PixelRect& window,
                         bool writeAovs) {
    rt::BufferPlan unlimited =
        rt::planBuffers(gpuScene, window.width(), window.height(), a.tilePixels, rt::kUnlimitedDevice);
    rt::MemoryEstimate memory = rt::estimateRenderMemory(unlimited, rt::isFloatFormat(a.output), writeAovs);
    rt::checkHostMemory(memory, rt::availableHostMemory());
}

// OpenImageIO's encoder module, when a file needs it, loading while the
// device renders. Only now: dlopen holds the dynamic linker's lock, so loading
// it earlier would hold up the Vulkan driver's own load.
bool needsImageModule(const rt::RenderArgs& a, const rt::AovSelection& aovs) {
    std::vector<std::filesystem::path> outputs = rt::aovSidecarPaths(a.output, aovs);
    outputs.push_back(a.output);
    return rt::needsImageModule(outputs);
}

std::future<rt::ImageModule> loadImageModuleIfNeeded(const rt::RenderArgs& a, const rt::AovSelection& aovs) {
    return needsImageModule(a, aovs) ? rt::loadImageModuleAsync() : std::future<rt::ImageModule>();
}

// The render on the device, feeding the progress display. Its passes' plans
// are checked against this device's limits first: what it cannot hold is
// refused (exit 2) before anything renders.
rt::Image renderOnDevice(const rt::RenderArgs& a, const rt::vk::Context& ctx, const rt::GpuScene& gpuScene,
                         const rt::PixelRect& window, const rt::vk::Sampling& sampling, rt::vk::RenderStats& stats,
                         rt::AovImages& aovImages, rt::ProgressDisplay& progress, rt::vk::FinishedPart& finished,
                         const rt::vk::SpecializedKernel& specialized) {
    rt::vk::RenderOptions options;
    options.specialized = &specialized;
    options.region = window;
    options.cancel = &gCancel;
    options.finished = &finished;
    options.maxTilePixels = a.tilePixels;
    options.countProgress = progress.countsWithinTiles();
    options.onProgress = [&](double fraction) { progress.update(fraction); };
    return rt::vk::renderSampled(ctx, gpuScene, options, sampling, stats, &aovImages);
}

// The image and its AOV files, encoded in memory.
std::vector<rt::FileBytes> encodeOutputs(const rt::RenderArgs& a, const rt::Image& image,
                                         const rt::AovImages& aovImages, const rt::AovSelection& aovs,
                                         const rt::ImageMetadata& metadata, std::future<rt::ImageModule>& imageModule) {
    const rt::WriteOptions options = rt::writeOptions(a.quality, a.exrHalf, metadata);
    std::optional<rt::ImageModule> module;
    if (imageModule.valid()) module = imageModule.get();
    return rt::encodeImageFiles(rt::outputFiles(a.output, image, aovImages, aovs, options), options,
                                module ? &*module : nullptr);
}

// What the kept tiles of this render must match, and the fingerprint that
// goes into them and into its EXR files' band identity.
rt::KeptIdentity keptIdentity(const rt::Scene& scene, const rt::GpuScene& packed, const rt::PixelRect& window,
                              const rt::AovSelection& aovs) {
    return rt::KeptIdentity{rt::renderFingerprint(packed, scene), uint32_t(scene.render.width),
                            uint32_t(scene.render.height), window, aovs};
}

// --continue: the rows an interrupted run of this output kept, if they are of this render.
std::optional<rt::KeptTiles> keptTilesToContinue(const rt::RenderArgs& a, const rt::KeptIdentity& identity) {
    const std::filesystem::path path = rt::keptTilesPath(a.output);
    std::optional<rt::KeptTiles> kept = rt::readKeptTiles(path);
    if (kept) rt::checkKeptTilesBelong(*kept, identity, path);
    else if (!a.quiet)
        std::cerr << "note: no kept tiles in " << path.string() << "; rendering every row\n";
    return kept;
}

// An interrupted render keeps its finished rows, with those of the run it
// continued, beside the output for --continue (written all or none like any
// output); the stop then goes on to exit 128 + the signal.
[[noreturn]] void keepFinishedRows(const rt::RenderArgs& a, const rt::KeptIdentity& identity,
                                   const std::optional<rt::KeptTiles>& kept, const rt::vk::FinishedPart& finished) {
    const std::string path = rt::keptTilesPath(a.output).string();
    const uint32_t rowsBefore = kept ? kept->rows : 0;
    const std::string total = " of " + std::to_string(identity.window.height()) + " rows kept in " + path;
    if (finished.rows == 0) {
        if (rowsBefore == 0) throw rt::vk::RenderCancelled();
        throw rt::Error(rt::ErrorKind::Cancelled, "interrupted; no image written; " + std::to_string(rowsBefore) + total);
    }
    const rt::KeptTiles now = rt::keptAfter(kept, identity, finished.image, finished.aovs, finished.rows);
    try {
        rt::writeFilesAtomically({{path, rt::keptTilesBytes(now)}});
    } catch (const rt::FileError& e) {
        throw rt::Error(rt::ErrorKind::Cancelled,
                        std::string("interrupted; no image written, and the finished rows could not be kept: ") + e.what());
    }
    throw rt::Error(rt::ErrorKind::Cancelled, "interrupted; no image written; " + std::to_string(now.rows) + total);
}

// After a successful render its kept tiles, if any, are spent.
void removeKeptTiles(const rt::RenderArgs& a) {
    const std::filesystem::path path = rt::keptTilesPath(a.output);
    std::error_code ec;
    if (!std::filesystem::remove(path, ec) && ec)
        std::cerr << "warning: " << path.string() << ": cannot remove the spent kept tiles: " << ec.message() << "\n";
}

// The summary line and --stats, once the files are written.
void reportRender(const rt::RenderArgs& a, const rt::RenderReport& report) {
    if (!a.quiet) std::cerr << rt::summaryLine(report) << "\n";
    if (a.stats) std::cout << rt::statsText(report);
}

// Validation messages are counted until the device is gone; any is a failure.
void checkValidationMessages() {
    uint32_t count = rt::vk::validationMessageCount();
    if (count > 0) throw rt::FailureError("Vulkan validation reported " + std::to_string(count) + " message(s)");
}

void runRender(const rt::RenderArgs& a) {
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
    const std::optional<std::filesystem::path> kernelCache = rt::vk::kernelCacheDirectory();
    // Before the device starts on its thread: lavapipe reads the count when it is created.
    const unsigned cpuThreads = rt::vk::setCpuDeviceThreads(a.threads);
    const bool capped = rt::addressSpaceCapped();
    if (capped) rt::requireAddressSpace(rt::deviceCreationAddressSpace(), "creating the Vulkan device");
    rt::vk::PendingContext device({devicePreference(a.device), validationRequested()});
    if (capped) device.get();
    const rt::Scene scene = loadScene(a, aovs);
    const rt::PixelRect window = renderWindow(a, scene);
    report.times.load = secondsSince(start);

    // Plan: the packed scene, the rows this run renders (the window, below
    // those a stopped run kept) and the host memory it needs.
    auto phase = Clock::now();
    const rt::GpuScene gpuScene = packForGpu(a, scene, aovs.any());
    const rt::KeptIdentity identity = keptIdentity(scene, gpuScene, window, aovs);
    const std::optional<rt::KeptTiles> kept =
        a.continueRender ? keptTilesToContinue(a, identity) : std::optional<rt::KeptTiles>();
    rt::PixelRect remaining = window;
    if (kept) remaining.y0 += kept->rows;
    report.width = window.width();
    report.height = window.height();
    report.fullWidth = gpuScene.width;
    report.fullHeight = gpuScene.height;
    report.region = window;
    report.specialization = rt::describeSpecialization(gpuScene);
    report.times.pack = secondsSince(phase);
    report.times.bvhBuild = gpuScene.bvhBuildSeconds;
    preflightHostMemory(a, gpuScene, window, aovs.any());
    // The first pass's kernel, specialized on its own thread while the device
    // starts (AOV images are always given; the progress mode decides the count).
    // Not under an address-space cap, where each step's room is checked alone.
    const rt::vk::Sampling sampling{uint32_t(scene.render.samples), scene.render.aaThreshold};
    const rt::ProgressDisplay::Mode progressMode = rt::ProgressDisplay::modeFor(a.quiet);
    const rt::vk::SpecializedKernel specialized =
        capped ? rt::vk::SpecializedKernel()
               : rt::vk::SpecializedKernel(rt::vk::renderKernelModule(gpuScene.precision),
                                           rt::vk::firstPassSpecialization(
                                               gpuScene, sampling, rt::ProgressDisplay::countsWithinTiles(progressMode), true),
                                           kernelCache);
    // Only now: packing needs no device, and a kernel not in the cache is
    // specialized while the driver loads rather than after (a scene's first
    // 64x36 render 0.200 -> 0.171 s, docs/bench/attempts.md).
    device.waitForDeviceChoice();

    // Render.
    const rt::vk::Context& ctx = device.get();
    report.times.device = device.creationSeconds();
    report.device = &ctx.info;
    if (ctx.info.type == VK_PHYSICAL_DEVICE_TYPE_CPU) report.cpuThreads = cpuThreads;
    else if (a.threads && !a.quiet)
        std::cerr << "note: --threads sets a CPU device's threads; " << ctx.info.name << " is a "
                  << rt::vk::deviceTypeName(ctx.info.type) << ", so it is ignored\n";
    if (capped)
        rt::requireAddressSpace(rt::kCompileAddressSpace + (needsImageModule(a, aovs) ? rt::kImageModuleAddressSpace : 0),
                                "compiling the kernel and writing the image");
    std::future<rt::ImageModule> imageModule = loadImageModuleIfNeeded(a, aovs);
    if (capped && imageModule.valid()) imageModule.wait();
    rt::AovImages aovImages;
    rt::ProgressDisplay progress(progressMode);
    rt::vk::FinishedPart finished;
    rt::Image image;
    try {
        image = renderOnDevice(a, ctx, gpuScene, remaining, sampling, report.stats, aovImages, progress, finished,
                               specialized);
    } catch (const rt::vk::RenderCancelled&) {
        keepFinishedRows(a, identity, kept, finished);
    }
    if (kept) rt::putKeptRowsOnTop(*kept, image, aovImages);
    report.kernelSource = rt::vk::kernelSourceName(specialized.source());
    // The device's work is over: a validation message from any of it fails
    // the run before a file is touched.
    const rt::vk::DeviceInfo deviceInfo = ctx.info;
    report.device = &deviceInfo;
    device.destroy();
    checkValidationMessages();

    // Encode, then write every file (the statistics too) all or none, then report.
    phase = Clock::now();
    progress.setPhase(rt::RenderPhase::Encoding);
    // With $SOURCE_DATE_EPOCH nothing that varies from run to run goes into the metadata.
    const std::optional<double> seconds = sourceDate ? std::nullopt : std::optional<double>(secondsSince(start));
    const rt::BandIdentity band{identity.fingerprint, identity.fullWidth, identity.fullHeight, window,
                                report.sceneFile, deviceInfo.name, seconds};
    const rt::ImageMetadata metadata{rt::imageDescription(report, seconds),
                                     rt::exifDateTime(sourceDate.value_or(std::time(nullptr))), rt::bandAttributes(band)};
    std::vector<rt::FileBytes> files = encodeOutputs(a, image, aovImages, aovs, metadata, imageModule);
    // The statistics are written with the images, so their write time is the encoding's.
    report.times.write = secondsSince(phase);
    report.times.total = secondsSince(start);
    if (!a.statsJson.empty()) files.push_back({a.statsJson, rt::statsJsonBytes(report)});
    progress.setPhase(rt::RenderPhase::Writing);
    rt::writeFilesAtomically(files);
    gOutputsCommitted = true;
    removeKeptTiles(a);
    progress.finish();
    reportRender(a, report);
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
                  << "   subgroup: " << d.subgroupSize << " lanes\n"
                  << "   rayquery: " << (d.hasRayQuery ? "yes (unused: the renderer traces its own BVH)" : "no") << "\n"
                  << "   memory:  " << (rt::vk::backsMemoryWithFiles(d) ? "in a file (ulimit -f bounds it)" : "on the heap")
                  << "\n"
                  << "   usable:  " << (d.unsuitableReason.empty() ? "yes" : "no: " + d.unsuitableReason)
                  << (chosen && *chosen == d.index ? " (default)" : "") << "\n";
    }
    if (devices.empty()) std::cout << "no Vulkan devices found\n";
}

// The line after "error: ".
std::string messageOf(const rt::Error& e) {
    if (e.kind() == rt::ErrorKind::Bug) return std::string("internal error: ") + e.what();
    return e.what();
}

// The command the line names, run.
void runCommand(const rt::CommandLine& line) {
    switch (line.command) {
        case rt::Command::Render: return runRender(line.render);
        case rt::Command::Stitch:
            // As a render's writes: a first signal lets the files be written, a second removes their temporaries.
            installStopSignalHandlers();
            return rt::runStitch(line.stitch);
        case rt::Command::Validate: return runSceneCommand(line.sceneFile, false);
        case rt::Command::Info: return runSceneCommand(line.sceneFile, true);
        case rt::Command::Devices: return runDevices();
    }
}

}  // namespace

int main(int argc, char** argv) {
    try {
        ignoreFileSizeSignal();
        const rt::CommandLine line = rt::parseCommandLine(argc, argv);
        if (line.printedExitCode) return *line.printedExitCode;
        rt::allowReadsUnder(line.allowRead);
        runCommand(line);
        flushStandardOutput();
        return rt::kExitOk;
    } catch (const rt::Error& e) {
        return fail(rt::exitCodeOf(e.kind(), gStopSignal.load()), messageOf(e));
    } catch (const std::bad_alloc&) {  // running out of memory anywhere is a failure with a message, not an abort
        return fail(rt::kExitFailure, "out of memory");
    } catch (const std::exception& e) {  // a library's own (std::filesystem, std::thread): a failure
        return fail(rt::kExitFailure, e.what());
    }
}
