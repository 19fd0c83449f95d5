// One Vulkan context for all GPU tests in a binary, and a runner for the
// intersection test kernel. Honours RAYTRACE_DEVICE and RAYTRACE_VALIDATION
// like the CLI; with validation on, any validation message fails the run.
#pragma once

#include <vector>

#include <glm/geometric.hpp>

#include "context.h"
#include "scene.h"
#include "test_layout.h"

namespace rt::test {

const vk::Context& gpuContext();

std::vector<gpu::TestResult> runQueries(const std::vector<gpu::TestQuery>& queries,
                                        Precision precision = Precision::Float32);

// Query builders.
gpu::TestQuery sphereQuery(glm::vec3 origin, glm::vec3 dir, glm::vec3 center, float radius, uint32_t method,
                           float tMin = 0.0f, float tMax = 3.4e38f);
gpu::TestQuery triangleQuery(glm::vec3 origin, glm::vec3 dir, glm::vec3 v0, glm::vec3 v1, glm::vec3 v2,
                             uint32_t method, float tMin = 0.0f, float tMax = 3.4e38f);
gpu::TestQuery cylinderQuery(glm::vec3 origin, glm::vec3 dir, glm::vec3 base, glm::vec3 top, float radius,
                             bool caps, uint32_t method, float tMin = 0.0f, float tMax = 3.4e38f);
gpu::TestQuery offsetQuery(glm::vec3 p, glm::vec3 n, glm::vec3 w, uint32_t method, float epsilon = 1e-4f);

inline bool isHit(const gpu::TestResult& r) { return r.hit.w != 0.0f; }

}  // namespace rt::test
