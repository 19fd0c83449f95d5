#include "embree_scene.h"

#include <string>

#include "error.h"
#include "user_geometry.h"
#include "zero_area.h"

namespace embree_ref {
namespace {

void checkDevice(RTCDevice device, const char* what) {
    RTCError error = rtcGetDeviceError(device);
    if (error != RTC_ERROR_NONE)
        throw rt::FailureError(std::string("Embree: ") + what + " failed (RTCError " + std::to_string(int(error)) +
                               ")");
}

// Zero-area triangles are left out: the kernel never hits them either
// (host/scene/zero_area.h decides, with the kernel's float arithmetic).
RTCGeometry triangleGeometry(RTCDevice device, const std::vector<rt::Triangle>& triangles,
                             std::vector<uint32_t>& sceneIndex) {
    for (uint32_t i = 0; i < triangles.size(); ++i)
        if (!rt::zeroAreaInFloat32(triangles[i])) sceneIndex.push_back(i);
    RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0,
                                                                 RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                                 3 * sceneIndex.size()));
    auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0,
                                                                   RTC_FORMAT_UINT3, 3 * sizeof(unsigned),
                                                                   sceneIndex.size()));
    checkDevice(device, "allocating the triangle buffers");
    for (size_t k = 0; k < sceneIndex.size(); ++k) {
        const rt::Triangle& t = triangles[sceneIndex[k]];
        for (int corner = 0; corner < 3; ++corner) {
            const rt::point3& v = corner == 0 ? t.v0 : corner == 1 ? t.v1 : t.v2;
            for (int axis = 0; axis < 3; ++axis) vertices[9 * k + 3 * corner + axis] = v[axis];
            indices[3 * k + corner] = unsigned(3 * k + corner);
        }
    }
    rtcCommitGeometry(geometry);
    return geometry;
}

unsigned attach(RTCScene scene, RTCGeometry geometry) {
    unsigned id = rtcAttachGeometry(scene, geometry);
    rtcReleaseGeometry(geometry);
    return id;
}

}  // namespace

EmbreeScene::EmbreeScene(RTCDevice device, const rt::Scene& scene) {
    scene_ = rtcNewScene(device);
    rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
    if (!scene.triangles.empty())
        triangleGeom_ = attach(scene_, triangleGeometry(device, scene.triangles, triangleIndex_));
    if (!scene.spheres.empty()) sphereGeom_ = attach(scene_, sphereGeometry(device, scene.spheres));
    if (!scene.cylinders.empty()) cylinderGeom_ = attach(scene_, cylinderGeometry(device, scene.cylinders));
    rtcCommitScene(scene_);
    try {
        checkDevice(device, "building the scene");
    } catch (...) {
        rtcReleaseScene(scene_);  // no destructor runs for a constructor that throws
        throw;
    }
}

EmbreeScene::~EmbreeScene() { rtcReleaseScene(scene_); }

PrimitiveKind EmbreeScene::kindOf(unsigned geomID) const {
    if (geomID == RTC_INVALID_GEOMETRY_ID) return PrimitiveKind::None;
    if (geomID == triangleGeom_) return PrimitiveKind::Triangle;
    if (geomID == sphereGeom_) return PrimitiveKind::Sphere;
    if (geomID == cylinderGeom_) return PrimitiveKind::Cylinder;
    return PrimitiveKind::None;
}

}  // namespace embree_ref
