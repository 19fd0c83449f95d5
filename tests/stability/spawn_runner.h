// Runs the spawn kernel (tests/kernels/spawn_test.comp) on a batch of queries.
#pragma once

#include <vector>

#include <glm/vec3.hpp>

#include "gpu_test_env.h"
#include "test_layout.h"

namespace rt::stability {

std::vector<gpu::SpawnResult> runSpawnQueries(const std::vector<gpu::SpawnQuery>& queries);

// The query's own primitive, or its occluder, as the triangle the renderer
// would pack (with the host's zero-area verdict).
inline void setTriangle(gpu::SpawnQuery& q, glm::vec3 v0, glm::vec3 v1, glm::vec3 v2) {
    gpu::GpuTriangle t = test::packedTriangle(v0, v1, v2);
    q.a = t.v0;
    q.b = t.v1;
    q.c = t.v2;
}
inline void setOccluder(gpu::SpawnQuery& q, glm::vec3 v0, glm::vec3 v1, glm::vec3 v2) {
    gpu::GpuTriangle t = test::packedTriangle(v0, v1, v2);
    q.occluder0 = t.v0;
    q.occluder1 = t.v1;
    q.occluder2 = t.v2;
}

}  // namespace rt::stability
