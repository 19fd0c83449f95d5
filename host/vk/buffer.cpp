#include "buffer.h"

#include <algorithm>
#include <optional>
#include <string>

#include "check.h"

namespace rt::vk {
namespace {

std::optional<uint32_t> findMemoryType(const VkPhysicalDeviceMemoryProperties& props, uint32_t typeBits,
                                       VkMemoryPropertyFlags wanted) {
    for (uint32_t i = 0; i < props.memoryTypeCount; ++i)
        if ((typeBits & (1u << i)) && (props.memoryTypes[i].propertyFlags & wanted) == wanted) return i;
    return std::nullopt;
}

}  // namespace

Buffer createBuffer(const Context& ctx, VkDeviceSize size, VkBufferUsageFlags usage, BufferUse use) {
    Buffer b;
    b.size = size;
    VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    info.size = size;
    info.usage = usage;
    info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
    RT_VK_CHECK(vkCreateBuffer(ctx.device, &info, nullptr, &b.buffer));
    try {
        VkMemoryRequirements req;
        vkGetBufferMemoryRequirements(ctx.device, b.buffer, &req);
        const VkMemoryPropertyFlags visible = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT;
        std::optional<uint32_t> type;
        if (use == BufferUse::Readback)
            type = findMemoryType(ctx.memoryProperties, req.memoryTypeBits,
                                  visible | VK_MEMORY_PROPERTY_HOST_CACHED_BIT);
        if (!type)
            type = findMemoryType(ctx.memoryProperties, req.memoryTypeBits,
                                  visible | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
        if (!type) type = findMemoryType(ctx.memoryProperties, req.memoryTypeBits, visible);
        if (!type) throw FailureError("no host-visible memory type for a " + std::to_string(size) + "-byte buffer");
        b.coherent = ctx.memoryProperties.memoryTypes[*type].propertyFlags & VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
        VkMemoryAllocateInfo alloc{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
        alloc.allocationSize = req.size;
        b.allocationSize = req.size;
        alloc.memoryTypeIndex = *type;
        RT_VK_CHECK(vkAllocateMemory(ctx.device, &alloc, nullptr, &b.memory));
        RT_VK_CHECK(vkBindBufferMemory(ctx.device, b.buffer, b.memory, 0));
        RT_VK_CHECK(vkMapMemory(ctx.device, b.memory, 0, VK_WHOLE_SIZE, 0, &b.mapped));
    } catch (...) {
        destroyBuffer(ctx, b);
        throw;
    }
    return b;
}

void destroyBuffer(const Context& ctx, Buffer& b) {
    if (b.memory) vkFreeMemory(ctx.device, b.memory, nullptr);  // unmaps implicitly
    if (b.buffer) vkDestroyBuffer(ctx.device, b.buffer, nullptr);
    b = Buffer{};
}

void invalidateForHost(const Context& ctx, const Buffer& b) {
    if (b.coherent) return;
    VkMappedMemoryRange range{VK_STRUCTURE_TYPE_MAPPED_MEMORY_RANGE};
    range.memory = b.memory;
    range.size = VK_WHOLE_SIZE;
    RT_VK_CHECK(vkInvalidateMappedMemoryRanges(ctx.device, 1, &range));
}

MappedRange atomAlignedRange(VkDeviceSize offset, VkDeviceSize size, VkDeviceSize atom, VkDeviceSize allocationSize) {
    atom = std::max<VkDeviceSize>(1, atom);
    MappedRange r;
    r.offset = offset / atom * atom;
    VkDeviceSize end = (offset + size + atom - 1) / atom * atom;
    r.size = end >= allocationSize ? VK_WHOLE_SIZE : end - r.offset;
    return r;
}

void flushForDevice(const Context& ctx, const Buffer& b, VkDeviceSize offset, VkDeviceSize size) {
    if (b.coherent) return;
    MappedRange aligned = atomAlignedRange(offset, size, ctx.properties.limits.nonCoherentAtomSize, b.allocationSize);
    VkMappedMemoryRange range{VK_STRUCTURE_TYPE_MAPPED_MEMORY_RANGE};
    range.memory = b.memory;
    range.offset = aligned.offset;
    range.size = aligned.size;
    RT_VK_CHECK(vkFlushMappedMemoryRanges(ctx.device, 1, &range));
}

}  // namespace rt::vk
