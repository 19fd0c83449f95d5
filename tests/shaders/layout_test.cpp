// The C++ and GLSL views of every shared struct agree: upload structs with
// distinct field values, let the layout kernel read each field through the
// GLSL declarations, and compare the bits it writes back with the C++ fields.
#include <cstring>
#include <vector>

#include <gtest/gtest.h>

#include "buffer.h"
#include "gpu_test_env.h"
#include "kernel.h"
#include "test_shaders.h"

namespace rt::test {
namespace {

struct Words {
    std::vector<uint32_t> w;
    void put(const gpu::vec4& v) { for (int i = 0; i < 4; ++i) w.push_back(bits(v[i])); }
    void put(const gpu::uvec4& v) { for (int i = 0; i < 4; ++i) w.push_back(v[i]); }
    void put(uint32_t v) { w.push_back(v); }
    static uint32_t bits(float f) {
        uint32_t u;
        std::memcpy(&u, &f, 4);
        return u;
    }
};

float counter = 1.0f;
gpu::vec4 next4() {
    gpu::vec4 v{counter, counter + 0.25f, counter + 0.5f, counter + 0.75f};
    counter += 1.0f;
    return v;
}

template <typename T>
vk::Buffer upload(const vk::Context& ctx, const T* data, size_t bytes, VkBufferUsageFlags usage) {
    vk::Buffer b = vk::createBuffer(ctx, bytes, usage, vk::BufferUse::Upload);
    std::memcpy(b.mapped, data, bytes);
    return b;
}

TEST(SharedLayout, GlslReadsEveryFieldWhereCppWroteIt) {
    const vk::Context& ctx = gpuContext();
    gpu::FrameParams frame{next4(), next4(), next4(), next4(), next4(), next4(), next4(), next4(),
                           {101, 102, 103, 104}, {105, 106, 107, 108}, {109, 110, 111, 112}};
    gpu::GpuSphere spheres[2]{{next4(), 11}, {next4(), 12}};
    gpu::GpuTriangle triangles[2]{{next4(), next4(), next4(), 21, 23}, {next4(), next4(), next4(), 22, 24}};
    gpu::GpuCylinder cylinders[2]{{next4(), next4(), 31}, {next4(), next4(), 32}};
    gpu::GpuMaterial materials[2]{{next4(), next4(), next4(), next4()}, {next4(), next4(), next4(), next4()}};
    gpu::GpuLight lights[2]{{next4(), next4()}, {next4(), next4()}};
    gpu::GpuBvh4QuantizedNode nodes[2]{{next4(), {41, 42, 43, 44}, {45, 46, 47, 48}, {49, 50, 51, 52}},
                                       {next4(), {53, 54, 55, 56}, {57, 58, 59, 60}, {61, 62, 63, 64}}};
    gpu::GpuVertexNormals normals[2]{{next4(), next4(), next4()}, {next4(), next4(), next4()}};

    Words expected;
    expected.put(frame.eye); expected.put(frame.forward); expected.put(frame.rightScaled);
    expected.put(frame.upScaled); expected.put(frame.background); expected.put(frame.ambient);
    expected.put(frame.offsetParams); expected.put(frame.treeParams); expected.put(frame.imageSize);
    expected.put(frame.treeDepth); expected.put(frame.sceneCounts);
    expected.put(spheres[1].centerRadius); expected.put(spheres[1].material);
    expected.put(triangles[1].v0); expected.put(triangles[1].v1); expected.put(triangles[1].v2);
    expected.put(triangles[1].material); expected.put(triangles[1].normals);
    expected.put(cylinders[1].baseRadius); expected.put(cylinders[1].topCaps); expected.put(cylinders[1].material);
    expected.put(materials[1].kaShininess); expected.put(materials[1].kdReflectivity); expected.put(materials[1].ks);
    expected.put(materials[1].transmission);
    expected.put(lights[1].position); expected.put(lights[1].intensity);
    expected.put(nodes[1].originScaleX); expected.put(nodes[1].planesMin); expected.put(nodes[1].planesMax);
    expected.put(nodes[1].child);
    expected.put(normals[1].n0); expected.put(normals[1].n1); expected.put(normals[1].n2);

    const VkBufferUsageFlags storage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
    std::vector<vk::Buffer> buffers{
        upload(ctx, &frame, sizeof frame, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT),
        upload(ctx, spheres, sizeof spheres, storage),
        upload(ctx, triangles, sizeof triangles, storage),
        upload(ctx, cylinders, sizeof cylinders, storage),
        upload(ctx, materials, sizeof materials, storage),
        upload(ctx, lights, sizeof lights, storage),
        upload(ctx, nodes, sizeof nodes, storage),
        upload(ctx, normals, sizeof normals, storage),
        vk::createBuffer(ctx, expected.w.size() * 4, storage, vk::BufferUse::Readback)};

    vk::KernelDesc desc;
    desc.spirv = spirv::layout_test();
    desc.bindings.assign(9, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER);
    desc.bindings[0] = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
    vk::Kernel kernel = vk::createKernel(ctx, desc);
    for (uint32_t i = 0; i < buffers.size(); ++i) vk::bindBuffer(ctx, kernel, 0, i, buffers[i]);
    vk::runOnce(ctx, kernel, 1, 1);
    vk::invalidateForHost(ctx, buffers.back());
    std::vector<uint32_t> got(expected.w.size());
    std::memcpy(got.data(), buffers.back().mapped, got.size() * 4);
    for (size_t i = 0; i < got.size(); ++i) EXPECT_EQ(got[i], expected.w[i]) << "word " << i;

    vk::destroyKernel(ctx, kernel);
    for (vk::Buffer& b : buffers) vk::destroyBuffer(ctx, b);
}

}  // namespace
}  // namespace rt::test
