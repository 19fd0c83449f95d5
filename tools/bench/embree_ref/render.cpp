#include "render.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>
#include <type_traits>
#include <vector>

#include <glm/geometric.hpp>

#include "gpu_scene.h"
#include "surface.h"

namespace embree_ref {

RayCounts& RayCounts::operator+=(const RayCounts& o) {
    primary += o.primary;
    shadow += o.shadow;
    reflection += o.reflection;
    refraction += o.refraction;
    return *this;
}

namespace {

constexpr int kTileSide = 4;  // a packet of 16 is a 4 x 4 tile of pixels

// Everything a pixel's ray tree reads, fixed for the whole image.
struct Frame {
    const rt::Scene& scene;
    const EmbreeScene& accel;
    rt::CameraBasis basis;
    uint32_t maxDepth;  // 0 when no material reflects or transmits, as the kernel is specialized
};

struct PendingRay {
    Ray ray;
    float weight;
    uint32_t depth;
};

// One pixel's walk of its ray tree (the kernel's radiance()).
struct Lane {
    bool active = false;
    uint32_t x = 0, y = 0;
    Ray ray;
    float weight = 1.0f;
    uint32_t depth = 0;
    vec3 color{0.0f};
    std::vector<PendingRay> stack;
};

// What a lane's ray sees at its nearest hit, before any child.
struct Shaded {
    bool hit = false;
    SurfaceSample geometry;
    vec3 n{0.0f}, nf{0.0f};  // unit geometric normal and shading normal, facing the ray
    const rt::Material* m = nullptr;
    vec3 feelerFrom{0.0f};
    vec3 local{0.0f};
};

template <int W> using RayHitPacket = std::conditional_t<W == 1, RTCRayHit, RTCRayHit16>;
template <int W> using RayPacket = std::conditional_t<W == 1, RTCRay, RTCRay16>;

// Both packet types share Embree's SoA layout (a single ray is the N = 1
// case), so one set of accessors serves both widths.
template <int W> RTCRayN* raysOf(RayHitPacket<W>& p) { return RTCRayHitN_RayN(reinterpret_cast<RTCRayHitN*>(&p), W); }
template <int W> RTCHitN* hitsOf(RayHitPacket<W>& p) { return RTCRayHitN_HitN(reinterpret_cast<RTCRayHitN*>(&p), W); }

// W is a constant, so each store's SoA offset folds away.
template <int W> inline void setRay(RTCRayN* rays, unsigned i, const Ray& ray, float tfar) {
    constexpr unsigned n = W;
    RTCRayN_org_x(rays, n, i) = ray.origin.x;
    RTCRayN_org_y(rays, n, i) = ray.origin.y;
    RTCRayN_org_z(rays, n, i) = ray.origin.z;
    RTCRayN_dir_x(rays, n, i) = ray.dir.x;
    RTCRayN_dir_y(rays, n, i) = ray.dir.y;
    RTCRayN_dir_z(rays, n, i) = ray.dir.z;
    RTCRayN_tnear(rays, n, i) = 0.0f;
    RTCRayN_tfar(rays, n, i) = tfar;
    RTCRayN_time(rays, n, i) = 0.0f;
    RTCRayN_mask(rays, n, i) = 0xFFFFFFFFu;
    RTCRayN_id(rays, n, i) = i;
    RTCRayN_flags(rays, n, i) = 0;
}

template <int W>
void intersect(RTCScene scene, RTCIntersectContext* context, const int* valid, RayHitPacket<W>& packet) {
    if constexpr (W == 1)
        rtcIntersect1(scene, context, &packet);
    else
        rtcIntersect16(valid, scene, context, &packet);
}

template <int W> void occluded(RTCScene scene, RTCIntersectContext* context, const int* valid, RayPacket<W>& packet) {
    if constexpr (W == 1)
        rtcOccluded1(scene, context, &packet);
    else
        rtcOccluded16(valid, scene, context, &packet);
}

// The camera ray through the centre of pixel (x, y) (shaders/lib/camera.glsl).
Ray cameraRay(const Frame& f, uint32_t x, uint32_t y) {
    const rt::RenderSettings& r = f.scene.render;
    float sx = 2.0f * (float(x) + 0.5f) / float(r.width) - 1.0f;
    float sy = 1.0f - 2.0f * (float(y) + 0.5f) / float(r.height);
    return {f.scene.camera.eye, glm::normalize(f.basis.forward + sx * f.basis.rightScaled + sy * f.basis.upScaled)};
}

// The shading point of an Embree hit (the kernel's surfacePoint and the first half of shadeHit).
Shaded shadingPoint(const Frame& f, const Ray& ray, PrimitiveKind kind, unsigned primID, float t, float u, float v) {
    const rt::Scene& scene = f.scene;
    Shaded sh;
    sh.hit = true;
    uint32_t i = f.accel.sceneIndex(kind, primID);
    uint32_t material = 0;
    vec3 shadingN(0.0f);
    if (kind == PrimitiveKind::Sphere) {
        const rt::Sphere& s = scene.spheres[i];
        material = s.material;
        sh.geometry = sphereSurface(ray, t, s.center, s.radius);
    } else if (kind == PrimitiveKind::Triangle) {
        const rt::Triangle& tri = scene.triangles[i];
        material = tri.material;
        sh.geometry = triangleSurface(ray, tri.v0, tri.v1, tri.v2, vec2(u, v));
        if (tri.normals >= 0) {
            const rt::VertexNormals& vn = scene.vertexNormals[size_t(tri.normals)];
            shadingN = glm::normalize(vn.n0 * (1.0f - u - v) + vn.n1 * u + vn.n2 * v);
        }
    } else {
        const rt::Cylinder& c = scene.cylinders[i];
        material = c.material;
        sh.geometry = cylinderSurface(ray, t, c.base, c.top, c.radius, CylinderPart(int(u)));
    }
    sh.m = &scene.materials[material];
    sh.n = glm::normalize(sh.geometry.n);
    sh.nf = sh.n;
    if (shadingN != vec3(0.0f)) sh.nf = glm::dot(shadingN, sh.nf) >= 0.0f ? shadingN : -shadingN;
    sh.feelerFrom = feelerOrigin(sh.geometry, sh.n);
    sh.local = sh.m->ka * scene.render.ambient;
    return sh;
}

bool traceChild(const Frame& f, float k, float weight, uint32_t depth) {
    return k > 0.0f && depth < f.maxDepth && weight * k >= f.scene.render.minWeight;
}

// Every ray tree of up to W pixels at once: each pass traces the current ray
// of every lane still walking its tree as one packet, then their feelers one
// light at a time, then picks each lane's next ray as the kernel does.
template <int W> void traceLanes(const Frame& f, std::array<Lane, W>& lanes, RayCounts& counts) {
    const rt::Scene& scene = f.scene;
    RTCScene handle = f.accel.handle();
    bool coherent = true;  // the first pass holds the camera rays of neighbouring pixels
    while (std::any_of(lanes.begin(), lanes.end(), [](const Lane& l) { return l.active; })) {
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        context.flags = coherent ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
        coherent = false;

        alignas(64) RayHitPacket<W> packet;
        alignas(64) std::array<int, W> valid{};
        RTCRayN* rays = raysOf<W>(packet);
        RTCHitN* hits = hitsOf<W>(packet);
        for (unsigned i = 0; i < W; ++i) {
            valid[i] = lanes[i].active ? -1 : 0;
            setRay<W>(rays, i, lanes[i].ray, lanes[i].active ? INFINITY : -INFINITY);
            RTCHitN_geomID(hits, W, i) = RTC_INVALID_GEOMETRY_ID;
            RTCHitN_instID(hits, W, i, 0) = RTC_INVALID_GEOMETRY_ID;
        }
        intersect<W>(handle, &context, valid.data(), packet);

        std::array<Shaded, W> shaded;
        for (unsigned i = 0; i < W; ++i) {
            PrimitiveKind kind = f.accel.kindOf(RTCHitN_geomID(hits, W, i));
            if (lanes[i].active && kind != PrimitiveKind::None)
                shaded[i] = shadingPoint(f, lanes[i].ray, kind, RTCHitN_primID(hits, W, i), RTCRayN_tfar(rays, W, i),
                                         RTCHitN_u(hits, W, i), RTCHitN_v(hits, W, i));
        }

        rtcInitIntersectContext(&context);
        for (const rt::PointLight& light : scene.lights) {
            alignas(64) RayPacket<W> feelers;
            alignas(64) std::array<int, W> feeling{};
            RTCRayN* feelerRays = reinterpret_cast<RTCRayN*>(&feelers);
            for (unsigned i = 0; i < W; ++i) {
                const Shaded& sh = shaded[i];
                feeling[i] = sh.hit && glm::dot(sh.n, light.position - sh.geometry.p) > 0.0f ? -1 : 0;
                Ray feeler{sh.feelerFrom, light.position - sh.feelerFrom};  // reaches the light at t = 1
                setRay<W>(feelerRays, i, feeler, feeling[i] ? 1.0f : -INFINITY);
            }
            if (std::none_of(feeling.begin(), feeling.end(), [](int k) { return k != 0; })) continue;
            occluded<W>(handle, &context, feeling.data(), feelers);
            for (unsigned i = 0; i < W; ++i) {
                if (!feeling[i]) continue;
                ++counts.shadow;
                if (RTCRayN_tfar(feelerRays, W, i) < 0.0f) continue;  // occluded: Embree set tfar to -inf
                Shaded& sh = shaded[i];
                vec3 v = -glm::normalize(lanes[i].ray.dir);
                sh.local += phongDirectTerm(sh.nf, glm::normalize(light.position - sh.geometry.p), v, sh.m->kd,
                                            sh.m->ks, sh.m->shininess, light.intensity);
            }
        }

        for (unsigned i = 0; i < W; ++i) {
            Lane& lane = lanes[i];
            if (!lane.active) continue;
            const Shaded& sh = shaded[i];
            bool more = false;
            if (!sh.hit) {
                lane.color += lane.weight * scene.render.background;
            } else {
                lane.color += lane.weight * sh.local;
                float kt = sh.m->transparency;
                if (traceChild(f, kt, lane.weight, lane.depth)) {
                    lane.stack.push_back({refractedRay(lane.ray, sh.geometry, sh.n, sh.nf, sh.m->ior),
                                          lane.weight * kt, lane.depth + 1});
                    ++counts.refraction;
                }
                more = traceChild(f, sh.m->reflectivity, lane.weight, lane.depth);
                if (more) {
                    lane.weight *= sh.m->reflectivity;
                    ++lane.depth;
                    lane.ray = reflectedRay(lane.ray, sh.geometry, sh.n, sh.nf);
                    ++counts.reflection;
                }
            }
            if (!more) {
                if (lane.stack.empty()) {
                    lane.active = false;
                } else {
                    lane.ray = lane.stack.back().ray;
                    lane.weight = lane.stack.back().weight;
                    lane.depth = lane.stack.back().depth;
                    lane.stack.pop_back();
                }
            }
        }
    }
}

// Starts the ray trees of the pixels (x0 + i % side, y0 + i / side) inside
// the image, traces them and stores their colours.
template <int W>
void renderBlock(const Frame& f, uint32_t x0, uint32_t y0, uint32_t side, rt::Image& image, RayCounts& counts) {
    std::array<Lane, W> lanes;
    for (uint32_t i = 0; i < uint32_t(W); ++i) {
        Lane& lane = lanes[i];
        lane.x = x0 + i % side;
        lane.y = y0 + i / side;
        lane.active = lane.x < image.width && lane.y < image.height;
        if (!lane.active) continue;
        lane.ray = cameraRay(f, lane.x, lane.y);
        ++counts.primary;
    }
    traceLanes<W>(f, lanes, counts);
    for (const Lane& lane : lanes) {
        if (lane.x >= image.width || lane.y >= image.height) continue;
        float* p = image.pixel(lane.x, lane.y);
        p[0] = lane.color.r;
        p[1] = lane.color.g;
        p[2] = lane.color.b;
        p[3] = 1.0f;
    }
}

// A band of kTileSide rows: 4 x 4 packets, or its pixels one by one.
void renderBand(const Frame& f, TraceMode mode, uint32_t y0, rt::Image& image, RayCounts& counts) {
    if (mode == TraceMode::Packet16) {
        for (uint32_t x0 = 0; x0 < image.width; x0 += kTileSide)
            renderBlock<kTileSide * kTileSide>(f, x0, y0, kTileSide, image, counts);
        return;
    }
    for (uint32_t y = y0; y < std::min(image.height, y0 + kTileSide); ++y)
        for (uint32_t x = 0; x < image.width; ++x) renderBlock<1>(f, x, y, 1, image, counts);
}

bool anyMaterial(const rt::Scene& scene, float rt::Material::*field) {
    return std::any_of(scene.materials.begin(), scene.materials.end(),
                       [field](const rt::Material& m) { return m.*field > 0.0f; });
}

}  // namespace

RenderResult render(const rt::Scene& scene, const EmbreeScene& accel, TraceMode mode, unsigned threads) {
    const rt::RenderSettings& r = scene.render;
    bool branches = anyMaterial(scene, &rt::Material::reflectivity) || anyMaterial(scene, &rt::Material::transparency);
    Frame frame{scene, accel, rt::cameraBasis(scene.camera, r.width, r.height), branches ? uint32_t(r.maxDepth) : 0u};
    RenderResult result;
    result.image.width = uint32_t(r.width);
    result.image.height = uint32_t(r.height);
    result.image.rgba.assign(size_t(r.width) * size_t(r.height) * 4, 0.0f);

    // Bands handed out one at a time keep every thread busy to the end.
    const uint32_t bands = (result.image.height + kTileSide - 1) / kTileSide;
    std::atomic<uint32_t> nextBand{0};
    std::vector<RayCounts> counts(threads);
    auto start = std::chrono::steady_clock::now();
    std::vector<std::thread> workers;
    for (unsigned t = 0; t < threads; ++t)
        workers.emplace_back([&, t] {
            for (uint32_t band = nextBand++; band < bands; band = nextBand++)
                renderBand(frame, mode, band * kTileSide, result.image, counts[t]);
        });
    for (std::thread& worker : workers) worker.join();
    result.traceSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    for (const RayCounts& c : counts) result.rays += c;
    return result;
}

}  // namespace embree_ref
