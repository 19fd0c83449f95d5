// One Vulkan context for all GPU tests in a binary, and a runner for the
// intersection test kernel. Honours RAYTRACE_DEVICE and RAYTRACE_VALIDATION
// like the CLI; with validation on, any validation message fails the run.
#pragma once

#include <cstddef>
#include <cstring>
#include <span>
#include <vector>

#include <glm/geometric.hpp>

#include "context.h"
#include "scene.h"
#include "test_layout.h"

namespace rt::test {

const vk::Context& gpuContext();

// Runs a query kernel (queries at TEST_BINDING_QUERIES, results at
// TEST_BINDING_RESULTS, the query count as push constant, 64 per group) once
// over `count` queries of `querySize` bytes; returns the results' bytes. Each
// kernel is compiled on its first run and kept for the rest of the binary.
std::vector<std::byte> runQueryKernel(std::span<const uint32_t> spirv, const void* queries, size_t count,
                                      size_t querySize, size_t resultSize);

template <class Result, class Query>
std::vector<Result> runQueryKernel(std::span<const uint32_t> spirv, const std::vector<Query>& queries) {
    std::vector<std::byte> bytes = runQueryKernel(spirv, queries.data(), queries.size(), sizeof(Query), sizeof(Result));
    std::vector<Result> results(queries.size());
    std::memcpy(results.data(), bytes.data(), bytes.size());
    return results;
}

// How many query kernels this binary has compiled so far.
size_t queryKernelCompilations();

std::vector<gpu::TestResult> runQueries(const std::vector<gpu::TestQuery>& queries,
                                        Precision precision = Precision::Float32);

// A triangle as the renderer packs it (host/pack's packTriangle): v0.w holds
// the host's zero-area verdict, which the kernel's watertight test obeys.
gpu::GpuTriangle packedTriangle(glm::vec3 v0, glm::vec3 v1, glm::vec3 v2);

// Query builders; the primitives in them are packed as the renderer packs them.
gpu::TestQuery sphereQuery(glm::vec3 origin, glm::vec3 dir, glm::vec3 center, float radius, uint32_t method,
                           float tMin = 0.0f, float tMax = 3.4e38f);
gpu::TestQuery triangleQuery(glm::vec3 origin, glm::vec3 dir, glm::vec3 v0, glm::vec3 v1, glm::vec3 v2,
                             uint32_t method, float tMin = 0.0f, float tMax = 3.4e38f);
gpu::TestQuery cylinderQuery(glm::vec3 origin, glm::vec3 dir, glm::vec3 base, glm::vec3 top, float radius,
                             bool caps, uint32_t method, float tMin = 0.0f, float tMax = 3.4e38f);
gpu::TestQuery offsetQuery(glm::vec3 p, glm::vec3 n, glm::vec3 w, uint32_t method, float epsilon = 1e-4f);

inline bool isHit(const gpu::TestResult& r) { return r.hit.w != 0.0f; }

}  // namespace rt::test
