#include "band_identity.h"

#include <cstdio>
#include <cstdlib>
#include <span>

#include "buffer_plan.h"
#include "content_hash.h"
#include "error.h"
#include "gpu_scene.h"

namespace rt {
namespace {

// "x0 y0 x1 y1" and "W H", the attributes' own spelling.
bool parseNumbers(const std::string& text, std::span<uint32_t> into) {
    size_t at = 0;
    for (uint32_t& value : into) {
        unsigned long long parsed = 0;
        int used = 0;
        if (std::sscanf(text.c_str() + at, " %llu%n", &parsed, &used) != 1 || parsed > UINT32_MAX) return false;
        value = uint32_t(parsed);
        at += size_t(used);
    }
    return at == text.size();
}

}  // namespace

std::string renderFingerprint(const GpuScene& packed, const Scene& scene) {
    ContentHash hash;
    for (const PlannedBuffer& buffer : planSceneBuffers(packed))
        if (buffer.binding != RT_BINDING_BVH_NODES && buffer.binding != RT_BINDING_BVH_PRIMS) hash.add(buffer.contents);
    // The constants whose only effect is speed, statistics or the AOV outputs, at their defaults.
    Specialization specialization = packed.specialization;
    specialization[RT_SPEC_USE_BVH] = 0u;
    specialization[RT_SPEC_COUNT_RAYS] = 0u;
    specialization[RT_SPEC_SPECIALIZED] = 1u;
    specialization[RT_SPEC_WRITE_AOVS] = 0u;
    hash.addValue(specialization);
    hash.addValue(packed.precision);
    hash.addValue(scene.render.samples);
    hash.addValue(scene.render.aaThreshold.value_or(-1.0f));
    char text[17];
    std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash.state));
    return text;
}

std::string sizeText(uint32_t width, uint32_t height) { return std::to_string(width) + "x" + std::to_string(height); }

std::string windowText(const PixelRect& w) {
    return std::to_string(w.x0) + "," + std::to_string(w.y0) + "," + std::to_string(w.x1) + "," + std::to_string(w.y1);
}

std::vector<std::pair<std::string, std::string>> bandAttributes(const BandIdentity& id) {
    const std::string p = kBandAttributePrefix;
    std::vector<std::pair<std::string, std::string>> attributes = {
        {p + "fingerprint", id.fingerprint},
        {p + "image", std::to_string(id.fullWidth) + " " + std::to_string(id.fullHeight)},
        {p + "window", std::to_string(id.window.x0) + " " + std::to_string(id.window.y0) + " " +
                           std::to_string(id.window.x1) + " " + std::to_string(id.window.y1)},
        {p + "scene", id.scene},
        {p + "device", id.device},
    };
    if (id.seconds) {
        char seconds[32];
        std::snprintf(seconds, sizeof seconds, "%.17g", *id.seconds);
        attributes.push_back({p + "seconds", seconds});
    }
    return attributes;
}

BandIdentity bandIdentityOf(const std::vector<std::pair<std::string, std::string>>& attributes,
                            const std::string& file) {
    auto find = [&](const char* key) -> const std::string* {
        for (const auto& [name, value] : attributes)
            if (name == std::string(kBandAttributePrefix) + key) return &value;
        return nullptr;
    };
    auto required = [&](const char* key) -> const std::string& {
        if (const std::string* value = find(key)) return *value;
        throw InputError(file + ": no " + kBandAttributePrefix + key +
                         " attribute: not a band of a raytrace render (render bands with --tile or --region to .exr)");
    };
    auto malformed = [&](const char* key) {
        return InputError(file + ": malformed " + std::string(kBandAttributePrefix) + key + " attribute \"" +
                          required(key).substr(0, 40) + "\"");
    };
    BandIdentity id;
    id.fingerprint = required("fingerprint");
    uint32_t size[2], window[4];
    if (!parseNumbers(required("image"), size) || size[0] == 0 || size[1] == 0) throw malformed("image");
    if (!parseNumbers(required("window"), window) || window[0] >= window[2] || window[1] >= window[3] ||
        window[2] > size[0] || window[3] > size[1])
        throw malformed("window");
    id.fullWidth = size[0];
    id.fullHeight = size[1];
    id.window = PixelRect{window[0], window[1], window[2], window[3]};
    id.scene = required("scene");
    id.device = required("device");
    if (const std::string* seconds = find("seconds")) {
        char* end = nullptr;
        id.seconds = std::strtod(seconds->c_str(), &end);
        if (seconds->empty() || *end != '\0' || !(*id.seconds >= 0.0)) throw malformed("seconds");
    }
    return id;
}

}  // namespace rt
