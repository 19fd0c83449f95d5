#include "kernel.h"

#include "check.h"

namespace rt::vk {

Kernel createKernel(const Context& ctx, const KernelDesc& desc) {
    Kernel k;
    k.bindings = desc.bindings;
    try {
        VkShaderModuleCreateInfo moduleInfo{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
        moduleInfo.codeSize = desc.spirv.size_bytes();
        moduleInfo.pCode = desc.spirv.data();
        RT_VK_CHECK(vkCreateShaderModule(ctx.device, &moduleInfo, nullptr, &k.module));

        std::vector<VkDescriptorSetLayoutBinding> layoutBindings;
        std::vector<VkDescriptorPoolSize> poolSizes;
        for (uint32_t i = 0; i < desc.bindings.size(); ++i) {
            layoutBindings.push_back({i, desc.bindings[i], 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr});
            poolSizes.push_back({desc.bindings[i], desc.setCount});
        }
        VkDescriptorSetLayoutCreateInfo setInfo{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
        setInfo.bindingCount = uint32_t(layoutBindings.size());
        setInfo.pBindings = layoutBindings.data();
        RT_VK_CHECK(vkCreateDescriptorSetLayout(ctx.device, &setInfo, nullptr, &k.setLayout));

        VkPushConstantRange push{VK_SHADER_STAGE_COMPUTE_BIT, 0, desc.pushConstantSize};
        VkPipelineLayoutCreateInfo layoutInfo{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
        layoutInfo.setLayoutCount = 1;
        layoutInfo.pSetLayouts = &k.setLayout;
        layoutInfo.pushConstantRangeCount = desc.pushConstantSize ? 1 : 0;
        layoutInfo.pPushConstantRanges = &push;
        RT_VK_CHECK(vkCreatePipelineLayout(ctx.device, &layoutInfo, nullptr, &k.layout));

        std::vector<VkSpecializationMapEntry> entries;
        for (uint32_t i = 0; i < desc.specialization.size(); ++i)
            entries.push_back({i, uint32_t(i * sizeof(uint32_t)), sizeof(uint32_t)});
        VkSpecializationInfo spec{uint32_t(entries.size()), entries.data(), desc.specialization.size_bytes(),
                                  desc.specialization.data()};
        VkComputePipelineCreateInfo pipeInfo{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
        pipeInfo.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
        pipeInfo.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
        pipeInfo.stage.module = k.module;
        pipeInfo.stage.pName = "main";
        pipeInfo.stage.pSpecializationInfo = entries.empty() ? nullptr : &spec;
        pipeInfo.layout = k.layout;
        RT_VK_CHECK(vkCreateComputePipelines(ctx.device, VK_NULL_HANDLE, 1, &pipeInfo, nullptr, &k.pipeline));

        VkDescriptorPoolCreateInfo poolInfo{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
        poolInfo.maxSets = desc.setCount;
        poolInfo.poolSizeCount = uint32_t(poolSizes.size());
        poolInfo.pPoolSizes = poolSizes.data();
        RT_VK_CHECK(vkCreateDescriptorPool(ctx.device, &poolInfo, nullptr, &k.pool));
        VkDescriptorSetAllocateInfo alloc{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
        alloc.descriptorPool = k.pool;
        std::vector<VkDescriptorSetLayout> layouts(desc.setCount, k.setLayout);
        alloc.descriptorSetCount = desc.setCount;
        alloc.pSetLayouts = layouts.data();
        k.sets.resize(desc.setCount);
        RT_VK_CHECK(vkAllocateDescriptorSets(ctx.device, &alloc, k.sets.data()));
    } catch (...) {
        destroyKernel(ctx, k);
        throw;
    }
    return k;
}

void destroyKernel(const Context& ctx, Kernel& k) {
    for (VkBufferView view : k.views) vkDestroyBufferView(ctx.device, view, nullptr);
    if (k.pool) vkDestroyDescriptorPool(ctx.device, k.pool, nullptr);
    if (k.pipeline) vkDestroyPipeline(ctx.device, k.pipeline, nullptr);
    if (k.layout) vkDestroyPipelineLayout(ctx.device, k.layout, nullptr);
    if (k.setLayout) vkDestroyDescriptorSetLayout(ctx.device, k.setLayout, nullptr);
    if (k.module) vkDestroyShaderModule(ctx.device, k.module, nullptr);
    k = Kernel{};
}

namespace {

// One descriptor of the binding's type: a buffer range or a texel-buffer view.
void writeDescriptor(const Context& ctx, const Kernel& k, uint32_t set, uint32_t binding,
                     const VkDescriptorBufferInfo* buffer, const VkBufferView* view) {
    VkWriteDescriptorSet write{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    write.dstSet = k.sets.at(set);
    write.dstBinding = binding;
    write.descriptorCount = 1;
    write.descriptorType = k.bindings.at(binding);
    write.pBufferInfo = buffer;
    write.pTexelBufferView = view;
    vkUpdateDescriptorSets(ctx.device, 1, &write, 0, nullptr);
}

}  // namespace

void bindBuffer(const Context& ctx, const Kernel& k, uint32_t set, uint32_t binding, const Buffer& buffer) {
    VkDescriptorBufferInfo info{buffer.buffer, 0, VK_WHOLE_SIZE};
    writeDescriptor(ctx, k, set, binding, &info, nullptr);
}

void bindTexelBuffer(const Context& ctx, Kernel& k, uint32_t set, uint32_t binding, const Buffer& buffer,
                     VkFormat format) {
    VkBufferViewCreateInfo viewInfo{VK_STRUCTURE_TYPE_BUFFER_VIEW_CREATE_INFO};
    viewInfo.buffer = buffer.buffer;
    viewInfo.format = format;
    viewInfo.range = VK_WHOLE_SIZE;
    VkBufferView view = VK_NULL_HANDLE;
    RT_VK_CHECK(vkCreateBufferView(ctx.device, &viewInfo, nullptr, &view));
    k.views.push_back(view);
    writeDescriptor(ctx, k, set, binding, nullptr, &view);
}

void recordDispatch(VkCommandBuffer cmd, const Kernel& k, uint32_t set, uint32_t groupsX, uint32_t groupsY,
                    const void* pushData, uint32_t pushSize) {
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, k.pipeline);
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, k.layout, 0, 1, &k.sets.at(set), 0, nullptr);
    if (pushSize) vkCmdPushConstants(cmd, k.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, pushSize, pushData);
    vkCmdDispatch(cmd, groupsX, groupsY, 1);
    VkMemoryBarrier barrier{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    barrier.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
    barrier.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &barrier,
                         0, nullptr, 0, nullptr);
}

void runOnce(const Context& ctx, const Kernel& k, uint32_t groupsX, uint32_t groupsY, const void* pushData,
             uint32_t pushSize) {
    VkCommandPool pool = VK_NULL_HANDLE;
    VkFence fence = VK_NULL_HANDLE;
    auto cleanup = [&] {
        if (fence) vkDestroyFence(ctx.device, fence, nullptr);
        if (pool) vkDestroyCommandPool(ctx.device, pool, nullptr);
    };
    try {
        VkCommandPoolCreateInfo poolInfo{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
        poolInfo.queueFamilyIndex = ctx.queueFamily;
        RT_VK_CHECK(vkCreateCommandPool(ctx.device, &poolInfo, nullptr, &pool));
        VkCommandBufferAllocateInfo alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
        alloc.commandPool = pool;
        alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
        alloc.commandBufferCount = 1;
        VkCommandBuffer cmd;
        RT_VK_CHECK(vkAllocateCommandBuffers(ctx.device, &alloc, &cmd));
        VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
        begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
        RT_VK_CHECK(vkBeginCommandBuffer(cmd, &begin));
        recordDispatch(cmd, k, 0, groupsX, groupsY, pushData, pushSize);
        RT_VK_CHECK(vkEndCommandBuffer(cmd));
        VkFenceCreateInfo fenceInfo{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
        RT_VK_CHECK(vkCreateFence(ctx.device, &fenceInfo, nullptr, &fence));
        VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
        submit.commandBufferCount = 1;
        submit.pCommandBuffers = &cmd;
        RT_VK_CHECK(vkQueueSubmit(ctx.queue, 1, &submit, fence));
        RT_VK_CHECK(vkWaitForFences(ctx.device, 1, &fence, VK_TRUE, UINT64_MAX));
    } catch (...) {
        cleanup();
        throw;
    }
    cleanup();
}

}  // namespace rt::vk
