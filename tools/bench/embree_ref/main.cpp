// embree_ref: renders a raytrace scene file with Embree 3 on every CPU core,
// the same rays as `raytrace render` (see render.h), and prints one JSON line:
//   {"rays": N, "primary": .., "shadow": .., "reflection": .., "refraction": ..,
//    "trace_s": T, "build_s": B, "mode": "single|packet16", "threads": K, ...}
// trace_s covers the ray trees only: scene loading and rtcCommitScene are
// build_s or before it. tools/bench/peer.py and scaling.py run it beside
// raytrace and POV-Ray; tests/embree compares its images and counts with ours.
//
// (also written to --stats-json PATH, as `raytrace render` writes its stats).
//
// Usage: embree_ref SCENE.json [-o IMAGE.png] [--stats-json PATH] [--mode single|packet16]
//                   [--threads K] [--width W] [--height H] [--max-depth D]
#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include <CLI/CLI.hpp>
#include <embree3/rtcore.h>

#include "atomic_write.h"
#include "embree_scene.h"
#include "error.h"
#include "gpu_scene.h"
#include "image.h"
#include "render.h"
#include "scene_loader.h"

namespace {

struct Options {
    std::string scene;
    std::string output;
    std::string statsJson;
    embree_ref::TraceMode mode = embree_ref::TraceMode::Packet16;
    unsigned threads = std::max(1u, std::thread::hardware_concurrency());
    std::optional<int> width, height, maxDepth;
};

const std::map<std::string, embree_ref::TraceMode> kModes{{"single", embree_ref::TraceMode::Single},
                                                          {"packet16", embree_ref::TraceMode::Packet16}};

std::string modeName(embree_ref::TraceMode mode) {
    for (const auto& [name, value] : kModes)
        if (value == mode) return name;
    throw rt::BugError("a trace mode without a name");
}

// The reference mirrors the renderer's defaults (Embree's own triangle test
// standing in for the watertight one) and one camera ray per pixel: a scene
// asking for anything else would not count or shade the same rays.
void checkMirrored(const rt::Scene& scene, const std::string& path) {
    const rt::Methods defaults;
    const rt::Methods& m = scene.methods;
    auto refuse = [&](const std::string& what) {
        throw rt::InputError(path + ": embree_ref renders only " + what);
    };
    if (m.triangle != defaults.triangle || m.sphere != defaults.sphere || m.cylinder != defaults.cylinder ||
        m.offset != defaults.offset || m.precision != defaults.precision)
        refuse("the default numerical methods; its \"methods\" section asks for others");
    if (scene.render.samples != 1 || scene.render.aaThreshold) refuse("one camera ray per pixel (render.samples 1)");
}

void applyOverrides(const Options& o, rt::Scene& scene) {
    if (o.width) scene.render.width = *o.width;
    if (o.height) scene.render.height = *o.height;
    if (o.maxDepth) scene.render.maxDepth = *o.maxDepth;
}

void writePng(const std::string& path, const rt::Image& image) {
    rt::WriteOptions options;
    options.software = "embree_ref (Embree " RTC_VERSION_STRING ")";
    rt::ImageFile file = rt::colorFile(path, image, options);
    rt::writeFilesAtomically(rt::encodeImageFiles({file}, options, nullptr));
}

std::string reportLine(const Options& o, const rt::Scene& scene, const embree_ref::RenderResult& result,
                       double buildSeconds) {
    const embree_ref::RayCounts& r = result.rays;
    char line[1024];
    std::snprintf(line, sizeof line,
                  "{\"rays\": %llu, \"primary\": %llu, \"shadow\": %llu, \"reflection\": %llu, "
                  "\"refraction\": %llu, \"trace_s\": %.6f, \"build_s\": %.6f, \"mode\": \"%s\", "
                  "\"threads\": %u, \"width\": %d, \"height\": %d, \"max_depth\": %d, \"embree\": \"%s\"}\n",
                  (unsigned long long)r.total(), (unsigned long long)r.primary, (unsigned long long)r.shadow,
                  (unsigned long long)r.reflection, (unsigned long long)r.refraction, result.traceSeconds,
                  buildSeconds, modeName(o.mode).c_str(), o.threads, scene.render.width, scene.render.height,
                  scene.render.maxDepth, RTC_VERSION_STRING);
    return line;
}

int run(const Options& o) {
    if (!o.output.empty()) {
        rt::checkOutputPath(o.output);
        if (std::filesystem::path(o.output).extension() != ".png")
            throw rt::InputError(o.output + ": embree_ref writes .png only");
    }
    if (!o.statsJson.empty()) rt::checkWritablePath(o.statsJson);
    rt::LoadedScene loaded = rt::loadSceneFile(o.scene);
    applyOverrides(o, loaded.scene);
    checkMirrored(loaded.scene, o.scene);
    // The same float geometry the renderer traces: moved so the eye is at the origin.
    rt::Scene scene = rt::eyeRelative(loaded.scene);
    scene.vertexNormals = std::move(loaded.scene.vertexNormals);

    // Released on every path out, errors included.
    std::unique_ptr<RTCDeviceTy, decltype(&rtcReleaseDevice)> device(rtcNewDevice(nullptr), rtcReleaseDevice);
    if (!device) throw rt::FailureError("Embree: rtcNewDevice failed (RTCError " +
                                        std::to_string(int(rtcGetDeviceError(nullptr))) + ")");
    auto buildStart = std::chrono::steady_clock::now();
    embree_ref::EmbreeScene accel(device.get(), scene);
    double buildSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - buildStart).count();
    embree_ref::RenderResult result = embree_ref::render(scene, accel, o.mode, o.threads);
    if (!o.output.empty()) writePng(o.output, result.image);
    std::string line = reportLine(o, scene, result, buildSeconds);
    std::fputs(line.c_str(), stdout);
    if (!o.statsJson.empty())
        rt::writeFilesAtomically({{o.statsJson, std::vector<uint8_t>(line.begin(), line.end())}});
    return rt::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"Embree 3 reference: the scene's rays traced by Embree, timed without the build"};
    Options o;
    app.add_option("scene", o.scene, "Scene file (JSON, version 1)")->required();
    app.add_option("-o,--output", o.output, "Image to write (.png)");
    app.add_option("--stats-json", o.statsJson, "Write the JSON line to this file too");
    app.add_option("--mode", o.mode, "single: rtcIntersect1; packet16: 4x4 pixel packets, rtcIntersect16")
        ->transform(CLI::CheckedTransformer(kModes));
    app.add_option("--threads", o.threads, "Threads tracing (default: every core)")->check(CLI::Range(1u, 4096u));
    app.add_option("--width", o.width, "Image width (overrides the scene)")->check(CLI::Range(1, rt::kMaxImageSide));
    app.add_option("--height", o.height, "Image height (overrides the scene)")->check(CLI::Range(1, rt::kMaxImageSide));
    app.add_option("--max-depth", o.maxDepth, "Depth of the ray tree below the camera ray")
        ->check(CLI::Range(0, rt::kMaxReflectionDepth));
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? rt::kExitOk : rt::kExitInput;
    }
    try {
        return run(o);
    } catch (const rt::Error& e) {
        std::cerr << "embree_ref: " << e.what() << "\n";
        return rt::exitCodeOf(e.kind(), 0);
    } catch (const std::bad_alloc&) {
        std::cerr << "embree_ref: out of memory\n";
        return rt::kExitFailure;
    }
}
