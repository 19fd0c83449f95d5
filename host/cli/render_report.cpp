#include "render_report.h"

#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>

#include "version.h"


namespace rt {
namespace {

std::string format(const char* fmt, double value) {
    char buf[64];
    std::snprintf(buf, sizeof buf, fmt, value);
    return buf;
}

double mraysPerSecond(const vk::RenderStats& s) {
    return s.gpuSeconds > 0 ? double(s.totalRays()) / s.gpuSeconds / 1e6 : 0.0;
}

std::string sizeText(uint32_t width, uint32_t height) { return std::to_string(width) + "x" + std::to_string(height); }

// "64x32" or, for a window, "64x32 (region 0,16,64,48 of 64x64)".
std::string imageText(const RenderReport& r) {
    std::string text = sizeText(r.width, r.height);
    if (r.width != r.fullWidth || r.height != r.fullHeight)
        text += " (region " + std::to_string(r.region.x0) + "," + std::to_string(r.region.y0) + "," +
                std::to_string(r.region.x1) + "," + std::to_string(r.region.y1) + " of " +
                sizeText(r.fullWidth, r.fullHeight) + ")";
    return text;
}

}  // namespace

std::string imageDescription(const RenderReport& r, std::optional<double> renderSeconds) {
    const std::string time = renderSeconds ? ", " + format("%.3f", *renderSeconds) + " s" : "";
    return "raytrace render of " + r.sceneFile + ", " + imageText(r) + time + " on " + r.device->name;
}

WriteOptions writeOptions(int jpegQuality, bool exrHalf, const ImageMetadata& metadata) {
    WriteOptions options;
    options.jpegQuality = jpegQuality;
    options.exrHalf = exrHalf;
    options.software = kVersionText;
    options.description = metadata.description;
    options.dateTime = metadata.dateTime;
    options.exrAttributes = metadata.exrAttributes;
    return options;
}

std::string summaryLine(const RenderReport& r) {
    return "rendered " + imageText(r) + " in " +
           format("%.3f", r.times.total) + " s on " + r.device->name + " -> " + r.outputFile;
}

std::string statsText(const RenderReport& r) {
    const vk::RenderStats& s = r.stats;
    std::ostringstream os;
    os << "scene          " << r.sceneFile << "\n"
       << "image          " << imageText(r) << " -> " << r.outputFile << "\n"
       << "device         " << r.device->name << " (" << vk::deviceTypeName(r.device->type) << ", "
       << r.device->driver << ")\n"
       << "threads        " << (r.cpuThreads ? std::to_string(*r.cpuThreads) : "none (not a CPU device)") << "\n"
       << "specialized    " << r.specialization << "\n"
       << "kernel         " << r.kernelSource << "\n"
       << "rays           primary " << s.primaryRays << ", shadow " << s.shadowRays << ", reflection "
       << s.reflectionRays << ", refraction " << s.refractionRays << ", total " << s.totalRays() << "\n"
       << "time (s)       load " << format("%.4f", r.times.load) << ", pack " << format("%.4f", r.times.pack)
       << " (bvh build " << format("%.4f", r.times.bvhBuild) << ")"
       << ", device " << format("%.4f", r.times.device) << ", pipeline " << format("%.4f", s.pipelineSeconds)
       << ", upload " << format("%.4f", s.uploadSeconds) << ", render " << format("%.4f", s.gpuSeconds)
       << (s.gpuTimeFromTimestamps ? " (GPU timestamps)" : " (wall clock)") << ", readback "
       << format("%.4f", s.readbackSeconds) << ", write " << format("%.4f", r.times.write) << ", total "
       << format("%.4f", r.times.total) << "\n"
       << "tiles          " << s.tiles << " of " << s.tileRows << " rows\n"
       << "supersampled   " << s.supersampledPixels << " pixels\n"
       << "buffers        " << format("%.2f", double(s.sceneBufferBytes) / double(1 << 20)) << " MiB scene, "
       << format("%.2f", double(s.tileBufferBytes) / double(1 << 20)) << " MiB tiles in flight\n"
       << "throughput     " << format("%.2f", mraysPerSecond(s)) << " Mrays/s\n";
    return os.str();
}

// The device's measured loop limit: a count, "none", or "not measured" when the
// run needed no flat loop past it (vk/driver_facts.h).
static nlohmann::ordered_json loopLimitJson(const vk::DeviceInfo& d) {
    if (!d.maxLoopIterations) return "not measured";
    if (*d.maxLoopIterations == UINT64_MAX) return "none";
    return *d.maxLoopIterations;
}

std::vector<uint8_t> statsJsonBytes(const RenderReport& r) {
    const vk::RenderStats& s = r.stats;
    nlohmann::ordered_json j;
    j["scene"] = r.sceneFile;
    j["output"] = r.outputFile;
    j["width"] = r.width;
    j["height"] = r.height;
    j["region"] = {r.region.x0, r.region.y0, r.region.x1, r.region.y1};
    j["device"] = r.device->name;
    const vk::DeviceInfo& d = *r.device;
    j["driver"] = {{"name", d.driverName},
                   {"info", d.driverInfo},
                   {"version", vk::driverVersionString(d)},
                   {"subgroup_size", d.subgroupSize},
                   {"ray_query", d.hasRayQuery},
                   {"loop_iteration_limit", loopLimitJson(d)}};
    j["threads"] = r.cpuThreads ? nlohmann::ordered_json(*r.cpuThreads) : nlohmann::ordered_json(nullptr);
    j["specialization"] = r.specialization;
    j["kernel_source"] = r.kernelSource;
    j["rays"] = {{"primary", s.primaryRays},
                 {"shadow", s.shadowRays},
                 {"reflection", s.reflectionRays},
                 {"refraction", s.refractionRays},
                 {"total", s.totalRays()}};
    j["time_s"] = {{"load", r.times.load},         {"pack", r.times.pack}, {"bvh_build", r.times.bvhBuild},
                   {"device", r.times.device},     {"pipeline", s.pipelineSeconds},
                   {"upload", s.uploadSeconds},    {"render", s.gpuSeconds},
                   {"render_wall", s.renderSeconds}, {"readback", s.readbackSeconds},
                   {"write", r.times.write},       {"total", r.times.total}};
    j["render_time_source"] = s.gpuTimeFromTimestamps ? "timestamps" : "wall_clock";
    j["tiles"] = s.tiles;
    j["pixels"] = {{"supersampled", s.supersampledPixels}};
    j["tile_rows"] = s.tileRows;
    j["buffer_bytes"] = {{"scene", s.sceneBufferBytes}, {"tiles", s.tileBufferBytes}};
    j["mrays_per_s"] = mraysPerSecond(s);
    std::string text = j.dump(2) + "\n";
    return std::vector<uint8_t>(text.begin(), text.end());
}

}  // namespace rt
