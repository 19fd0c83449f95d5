#include "spawn_runner.h"

#include <algorithm>
#include <cstring>

#include "buffer.h"
#include "gpu_test_env.h"
#include "kernel.h"
#include "stability_shaders.h"

namespace rt::stability {

std::vector<gpu::SpawnResult> runSpawnQueries(const std::vector<gpu::SpawnQuery>& queries) {
    const vk::Context& ctx = test::gpuContext();
    vk::KernelDesc desc;
    desc.spirv = spirv::spawn_test_f32();
    desc.bindings = {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER};
    desc.pushConstantSize = sizeof(uint32_t);
    vk::Kernel kernel = vk::createKernel(ctx, desc);
    size_t count = std::max<size_t>(1, queries.size());
    vk::Buffer in = vk::createBuffer(ctx, count * sizeof(gpu::SpawnQuery), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                                     vk::BufferUse::Upload);
    vk::Buffer out = vk::createBuffer(ctx, count * sizeof(gpu::SpawnResult), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                                      vk::BufferUse::Readback);
    std::memcpy(in.mapped, queries.data(), queries.size() * sizeof(gpu::SpawnQuery));
    vk::bindBuffer(ctx, kernel, 0, TEST_BINDING_QUERIES, in);
    vk::bindBuffer(ctx, kernel, 0, TEST_BINDING_RESULTS, out);
    uint32_t n = uint32_t(queries.size());
    vk::runOnce(ctx, kernel, vk::groupCount(n, 64), 1, &n, sizeof(n));
    vk::invalidateForHost(ctx, out);
    std::vector<gpu::SpawnResult> results(queries.size());
    std::memcpy(results.data(), out.mapped, results.size() * sizeof(gpu::SpawnResult));
    vk::destroyBuffer(ctx, in);
    vk::destroyBuffer(ctx, out);
    vk::destroyKernel(ctx, kernel);
    return results;
}

}  // namespace rt::stability
