// A compute pipeline with one descriptor set of buffers, push constants and
// specialization constants 0..n-1. Used by the renderer and the test kernels.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <vulkan/vulkan.h>

#include "buffer.h"
#include "context.h"

namespace rt::vk {

struct KernelDesc {
    std::span<const uint32_t> spirv;
    std::vector<VkDescriptorType> bindings;  // binding i has type bindings[i]
    uint32_t pushConstantSize = 0;
    std::span<const uint32_t> specialization;  // constant_id i = specialization[i]
    uint32_t setCount = 1;  // descriptor sets, one per submission in flight
};

struct Kernel {
    VkShaderModule module = VK_NULL_HANDLE;
    VkDescriptorSetLayout setLayout = VK_NULL_HANDLE;
    VkPipelineLayout layout = VK_NULL_HANDLE;
    VkPipeline pipeline = VK_NULL_HANDLE;
    VkDescriptorPool pool = VK_NULL_HANDLE;
    std::vector<VkDescriptorSet> sets;
    std::vector<VkDescriptorType> bindings;
    std::vector<VkBufferView> views;  // of the texel-buffer bindings, destroyed with the kernel
};

Kernel createKernel(const Context& ctx, const KernelDesc& desc);
void destroyKernel(const Context& ctx, Kernel& kernel);
void bindBuffer(const Context& ctx, const Kernel& kernel, uint32_t set, uint32_t binding, const Buffer& buffer);
// Binds the whole buffer as a texel buffer of `format` (the binding's type must be a texel buffer).
void bindTexelBuffer(const Context& ctx, Kernel& kernel, uint32_t set, uint32_t binding, const Buffer& buffer,
                     VkFormat format);

// Group counts covering threadsX x threadsY with the kernel's workgroup size.
inline uint32_t groupCount(uint32_t threads, uint32_t groupSize) { return (threads + groupSize - 1) / groupSize; }

// Records kernel dispatch + a shader-write -> host-read barrier into cmd.
void recordDispatch(VkCommandBuffer cmd, const Kernel& kernel, uint32_t set, uint32_t groupsX, uint32_t groupsY,
                    const void* pushData, uint32_t pushSize);

// Runs one dispatch synchronously (test kernels and small jobs).
void runOnce(const Context& ctx, const Kernel& kernel, uint32_t groupsX, uint32_t groupsY,
             const void* pushData = nullptr, uint32_t pushSize = 0);

}  // namespace rt::vk
