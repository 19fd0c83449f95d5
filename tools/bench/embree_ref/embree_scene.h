// The rt::Scene as one committed Embree scene: the triangles as Embree's own
// triangle geometry, the spheres and cylinders as user geometry.
#pragma once

#include <cstdint>
#include <vector>

#include <embree3/rtcore.h>

#include "scene.h"

namespace embree_ref {

enum class PrimitiveKind { Triangle, Sphere, Cylinder, None };

class EmbreeScene {
public:
    // Builds and commits; throws rt::FailureError with Embree's message when
    // the device reports an error. `scene` must outlive this object.
    EmbreeScene(RTCDevice device, const rt::Scene& scene);
    ~EmbreeScene();
    EmbreeScene(const EmbreeScene&) = delete;
    EmbreeScene& operator=(const EmbreeScene&) = delete;

    RTCScene handle() const { return scene_; }
    PrimitiveKind kindOf(unsigned geomID) const;
    // The index into the rt::Scene array of that kind.
    uint32_t sceneIndex(PrimitiveKind kind, unsigned primID) const {
        return kind == PrimitiveKind::Triangle ? triangleIndex_[primID] : primID;
    }

private:
    RTCScene scene_ = nullptr;
    unsigned triangleGeom_ = RTC_INVALID_GEOMETRY_ID, sphereGeom_ = RTC_INVALID_GEOMETRY_ID,
             cylinderGeom_ = RTC_INVALID_GEOMETRY_ID;
    std::vector<uint32_t> triangleIndex_;  // Embree primID -> rt::Scene::triangles index
};

}  // namespace embree_ref
