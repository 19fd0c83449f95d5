#include "render_report.h"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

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

}  // namespace

std::string summaryLine(const RenderReport& r) {
    return "rendered " + std::to_string(r.width) + "x" + std::to_string(r.height) + " in " +
           format("%.3f", r.times.total) + " s on " + r.device->name + " -> " + r.outputFile;
}

std::string statsText(const RenderReport& r) {
    const vk::RenderStats& s = r.stats;
    std::ostringstream os;
    os << "scene          " << r.sceneFile << "\n"
       << "image          " << r.width << "x" << r.height << " -> " << r.outputFile << "\n"
       << "device         " << r.device->name << " (" << vk::deviceTypeName(r.device->type) << ", "
       << r.device->driver << ")\n"
       << "specialized    " << r.specialization << "\n"
       << "rays           primary " << s.primaryRays << ", shadow " << s.shadowRays << ", reflection "
       << s.reflectionRays << ", total " << s.totalRays() << "\n"
       << "time (s)       load " << format("%.4f", r.times.load) << ", pack " << format("%.4f", r.times.pack)
       << " (bvh build " << format("%.4f", r.times.bvhBuild) << ")"
       << ", device " << format("%.4f", r.times.device) << ", pipeline " << format("%.4f", s.pipelineSeconds)
       << ", upload " << format("%.4f", s.uploadSeconds) << ", render " << format("%.4f", s.gpuSeconds)
       << (s.gpuTimeFromTimestamps ? " (GPU timestamps)" : " (wall clock)") << ", readback "
       << format("%.4f", s.readbackSeconds) << ", write " << format("%.4f", r.times.write) << ", total "
       << format("%.4f", r.times.total) << "\n"
       << "tiles          " << s.tiles << "\n"
       << "throughput     " << format("%.2f", mraysPerSecond(s)) << " Mrays/s\n";
    return os.str();
}

void writeStatsJson(const std::filesystem::path& path, const RenderReport& r) {
    const vk::RenderStats& s = r.stats;
    nlohmann::ordered_json j;
    j["scene"] = r.sceneFile;
    j["output"] = r.outputFile;
    j["width"] = r.width;
    j["height"] = r.height;
    j["device"] = r.device->name;
    j["specialization"] = r.specialization;
    j["rays"] = {{"primary", s.primaryRays},
                 {"shadow", s.shadowRays},
                 {"reflection", s.reflectionRays},
                 {"total", s.totalRays()}};
    j["time_s"] = {{"load", r.times.load},         {"pack", r.times.pack}, {"bvh_build", r.times.bvhBuild},
                   {"device", r.times.device},     {"pipeline", s.pipelineSeconds},
                   {"upload", s.uploadSeconds},    {"render", s.gpuSeconds},
                   {"render_wall", s.renderSeconds}, {"readback", s.readbackSeconds},
                   {"write", r.times.write},       {"total", r.times.total}};
    j["render_time_source"] = s.gpuTimeFromTimestamps ? "timestamps" : "wall_clock";
    j["tiles"] = s.tiles;
    j["mrays_per_s"] = mraysPerSecond(s);
    std::ofstream out(path);
    out << j.dump(2) << "\n";
    if (!out) throw std::runtime_error(path.string() + ": cannot write the stats file");
}

}  // namespace rt
