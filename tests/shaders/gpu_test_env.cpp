#include "gpu_test_env.h"

#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <string>


#include <gtest/gtest.h>

#include "buffer.h"
#include "gpu_scene.h"
#include "kernel.h"
#include "test_shaders.h"

namespace rt::test {
namespace {

struct SharedContext {
    vk::Context ctx;
    // The query kernels, compiled once per binary and named by their SPIR-V
    // (embedded arrays, so the address identifies the kernel): compiling one
    // costs lavapipe ~10 ms of CPU, ten times a sweep point's dispatch, and
    // the stability sweep makes 188 calls (docs/testing.md).
    std::map<const uint32_t*, vk::Kernel> queryKernels;
    size_t queryKernelCompilations = 0;
    SharedContext() {
        const char* device = std::getenv("RAYTRACE_DEVICE");
        const char* validation = std::getenv("RAYTRACE_VALIDATION");
        ctx = vk::createContext({device ? device : "", validation && std::string(validation) == "1"});
    }
    ~SharedContext() {
        for (auto& [spirv, kernel] : queryKernels) vk::destroyKernel(ctx, kernel);
        vk::destroyContext(ctx);
    }
};

SharedContext& shared() {
    static SharedContext s;
    return s;
}

// Fails the test binary if the validation layer said anything during it.
class ValidationEnvironment : public ::testing::Environment {
public:
    void TearDown() override { EXPECT_EQ(vk::validationMessageCount(), 0u) << "Vulkan validation messages"; }
};
const auto* gValidationEnv = ::testing::AddGlobalTestEnvironment(new ValidationEnvironment);

gpu::vec4 v4(glm::vec3 v, float w) { return {v.x, v.y, v.z, w}; }

const vk::Kernel& queryKernel(std::span<const uint32_t> spirv) {
    SharedContext& s = shared();
    auto found = s.queryKernels.find(spirv.data());
    if (found != s.queryKernels.end()) return found->second;
    vk::KernelDesc desc;
    desc.spirv = spirv;
    desc.bindings = {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER};
    desc.pushConstantSize = sizeof(uint32_t);
    const vk::Kernel& kernel = s.queryKernels.emplace(spirv.data(), vk::createKernel(s.ctx, desc)).first->second;
    ++s.queryKernelCompilations;
    return kernel;
}

}  // namespace

const vk::Context& gpuContext() { return shared().ctx; }

size_t queryKernelCompilations() { return shared().queryKernelCompilations; }

std::vector<std::byte> runQueryKernel(std::span<const uint32_t> spirv, const void* queries, size_t count,
                                      size_t querySize, size_t resultSize) {
    const vk::Context& ctx = gpuContext();
    const vk::Kernel& kernel = queryKernel(spirv);
    size_t slots = std::max<size_t>(1, count);  // no zero-sized buffers
    vk::Buffer in = vk::createBuffer(ctx, slots * querySize, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::BufferUse::Upload);
    vk::Buffer out = vk::createBuffer(ctx, slots * resultSize, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                                      vk::BufferUse::Readback);
    if (count) {
        std::memcpy(in.mapped, queries, count * querySize);
        vk::flushForDevice(ctx, in, 0, count * querySize);
    }
    vk::bindBuffer(ctx, kernel, 0, TEST_BINDING_QUERIES, in);
    vk::bindBuffer(ctx, kernel, 0, TEST_BINDING_RESULTS, out);
    uint32_t n = uint32_t(count);
    vk::runOnce(ctx, kernel, vk::groupCount(n, 64), 1, &n, sizeof(n));
    vk::invalidateForHost(ctx, out);
    std::vector<std::byte> results(count * resultSize);
    if (count) std::memcpy(results.data(), out.mapped, results.size());
    vk::destroyBuffer(ctx, in);
    vk::destroyBuffer(ctx, out);
    return results;
}

std::vector<gpu::TestResult> runQueries(const std::vector<gpu::TestQuery>& queries, Precision precision) {
    return runQueryKernel<gpu::TestResult>(
        precision == Precision::Float64 ? spirv::intersect_test_f64() : spirv::intersect_test_f32(), queries);
}

gpu::GpuTriangle packedTriangle(glm::vec3 v0, glm::vec3 v1, glm::vec3 v2) {
    Triangle t;
    t.v0 = v0;
    t.v1 = v1;
    t.v2 = v2;
    return packTriangle(t);
}

gpu::TestQuery sphereQuery(glm::vec3 origin, glm::vec3 dir, glm::vec3 center, float radius, uint32_t method,
                           float tMin, float tMax) {
    gpu::TestQuery q{};
    q.origin = v4(origin, tMin);
    q.dir = v4(dir, tMax);
    q.a = packSphere(Sphere{center, radius}).centerRadius;
    q.select = {RT_PRIM_SPHERE, method, 0, 0};
    return q;
}

gpu::TestQuery triangleQuery(glm::vec3 origin, glm::vec3 dir, glm::vec3 v0, glm::vec3 v1, glm::vec3 v2,
                             uint32_t method, float tMin, float tMax) {
    gpu::TestQuery q{};
    q.origin = v4(origin, tMin);
    q.dir = v4(dir, tMax);
    gpu::GpuTriangle packed = packedTriangle(v0, v1, v2);
    q.a = packed.v0;
    q.b = packed.v1;
    q.c = packed.v2;
    q.select = {RT_PRIM_TRIANGLE, method, 0, 0};
    return q;
}

gpu::TestQuery cylinderQuery(glm::vec3 origin, glm::vec3 dir, glm::vec3 base, glm::vec3 top, float radius,
                             bool caps, uint32_t method, float tMin, float tMax) {
    gpu::TestQuery q{};
    q.origin = v4(origin, tMin);
    q.dir = v4(dir, tMax);
    gpu::GpuCylinder packed = packCylinder(Cylinder{base, top, radius, caps});
    q.a = packed.baseRadius;
    q.b = packed.topCaps;
    q.select = {RT_PRIM_CYLINDER, method, 0, 0};
    return q;
}

gpu::TestQuery offsetQuery(glm::vec3 p, glm::vec3 n, glm::vec3 w, uint32_t method, float epsilon) {
    gpu::TestQuery q{};
    q.origin = v4(p, 0);
    q.dir = v4(n, 0);
    q.a = v4(w, epsilon);
    q.select = {TEST_QUERY_OFFSET, method, 0, 0};
    return q;
}

}  // namespace rt::test
