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
    VkDeviceSize allocationSize = 0;  // of `memory`, at least `size`
    void* mapped = nullptr;
    bool coherent = true;
};

enum class BufferUse { Upload, Readback };

Buffer createBuffer(const Context& ctx, VkDeviceSize size, VkBufferUsageFlags usage, BufferUse use);
void destroyBuffer(const Context& ctx, Buffer& buffer);

// Makes device writes visible to the host mapping (a no-op for coherent memory).
void invalidateForHost(const Context& ctx, const Buffer& buffer);
// Makes host writes to bytes [offset, offset + size) of the mapping visible to
// the device (a no-op for coherent memory).
void flushForDevice(const Context& ctx, const Buffer& buffer, VkDeviceSize offset, VkDeviceSize size);

struct MappedRange {
    VkDeviceSize offset = 0, size = 0;  // size may be VK_WHOLE_SIZE
};
// The smallest range a flush or invalidate may name that covers [offset,
// offset + size) of an allocation: offset rounded down and size rounded up to
// nonCoherentAtomSize, or VK_WHOLE_SIZE where that would pass the allocation's
// end (VUID-VkMappedMemoryRange-size-01390).
MappedRange atomAlignedRange(VkDeviceSize offset, VkDeviceSize size, VkDeviceSize atom, VkDeviceSize allocationSize);

}  // namespace rt::vk
