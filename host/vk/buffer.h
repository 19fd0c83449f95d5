// Host-visible buffers: scene data is written through a mapping, results are
// read through one (HOST_CACHED where the device offers it, for fast readback).
#pragma once

#include <vulkan/vulkan.h>

#include "context.h"

namespace rt::vk {

struct Buffer {
    VkBuffer buffer = VK_NULL_HANDLE;
    VkDeviceMemory memory = VK_NULL_HANDLE;
    VkDeviceSize size = 0;
    void* mapped = nullptr;
    bool coherent = true;
};

enum class BufferUse { Upload, Readback };

Buffer createBuffer(const Context& ctx, VkDeviceSize size, VkBufferUsageFlags usage, BufferUse use);
void destroyBuffer(const Context& ctx, Buffer& buffer);

// Makes device writes visible to the host mapping (a no-op for coherent memory).
void invalidateForHost(const Context& ctx, const Buffer& buffer);

}  // namespace rt::vk
